// Presets and JSON of the network options.
#include "core/net/net_options.h"

#include <nlohmann/json.hpp>

namespace prismcad {

ExtrusionNetOptions ExtrusionNetOptions::paper() { return ExtrusionNetOptions{}; }

ExtrusionNetOptions ExtrusionNetOptions::light() {
  ExtrusionNetOptions o;
  o.name = "light";
  o.encoder_channels = {16, 32, 64, 128, 256};
  o.strided_first_layer = true;
  o.op_hidden = 256;
  o.decoder2d_channels = {256, 32, 32, 16, 16, 8};
  o.envelope_channels = {256, 32, 32, 16, 16};
  return o;
}

Expected<ExtrusionNetOptions> ExtrusionNetOptions::preset(const std::string& name) {
  if (name == "paper") return paper();
  if (name == "light") return light();
  return Error(ErrorKind::InvalidValue, "unknown network preset '" + name + "' (expected paper or light)");
}

std::string ExtrusionNetOptions::to_json() const {
  nlohmann::json j;
  j["name"] = name;
  j["encoder_channels"] = encoder_channels;
  j["strided_first_layer"] = strided_first_layer;
  j["embedding"] = embedding;
  j["op_hidden"] = op_hidden;
  j["image_embedding"] = image_embedding;
  j["decoder2d_channels"] = decoder2d_channels;
  j["envelope_channels"] = envelope_channels;
  j["downsample_weight"] = downsample_weight;
  j["input_scale"] = input_scale;
  j["input_clamp"] = input_clamp;
  return j.dump();
}

Expected<ExtrusionNetOptions> ExtrusionNetOptions::from_json(const std::string& text) {
  try {
    auto j = nlohmann::json::parse(text);
    ExtrusionNetOptions o;
    o.name = j.at("name").get<std::string>();
    o.encoder_channels = j.at("encoder_channels").get<std::vector<int>>();
    o.strided_first_layer = j.at("strided_first_layer").get<bool>();
    o.embedding = j.at("embedding").get<int>();
    o.op_hidden = j.at("op_hidden").get<int>();
    o.image_embedding = j.at("image_embedding").get<int>();
    o.decoder2d_channels = j.at("decoder2d_channels").get<std::vector<int>>();
    o.envelope_channels = j.at("envelope_channels").get<std::vector<int>>();
    o.downsample_weight = j.at("downsample_weight").get<float>();
    o.input_scale = j.at("input_scale").get<float>();
    o.input_clamp = j.at("input_clamp").get<float>();
    if (o.encoder_channels.size() != 5 || o.decoder2d_channels.size() != 6 || o.envelope_channels.size() != 5)
      return Error(ErrorKind::Format, "network options: encoder needs 5, decoder2d 6, envelope 5 channel counts");
    return o;
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, std::string("network options JSON: ") + e.what());
  }
}

ProfileAutoencoderOptions ProfileAutoencoderOptions::paper() { return ProfileAutoencoderOptions{}; }

ProfileAutoencoderOptions ProfileAutoencoderOptions::light() {
  ProfileAutoencoderOptions o;
  o.name = "light";
  o.encoder_channels = {32, 32, 64, 128, 256, 64};
  o.decoder_channels = {256, 32, 32, 16, 16, 8};
  return o;
}

Expected<ProfileAutoencoderOptions> ProfileAutoencoderOptions::preset(const std::string& name) {
  if (name == "paper") return paper();
  if (name == "light") return light();
  return Error(ErrorKind::InvalidValue, "unknown autoencoder preset '" + name + "' (expected paper or light)");
}

std::string ProfileAutoencoderOptions::to_json() const {
  nlohmann::json j;
  j["name"] = name;
  j["encoder_channels"] = encoder_channels;
  j["embedding"] = embedding;
  j["decoder_channels"] = decoder_channels;
  j["leaky_slope"] = leaky_slope;
  j["input_scale"] = input_scale;
  j["input_clamp"] = input_clamp;
  return j.dump();
}

Expected<ProfileAutoencoderOptions> ProfileAutoencoderOptions::from_json(const std::string& text) {
  try {
    auto j = nlohmann::json::parse(text);
    ProfileAutoencoderOptions o;
    o.name = j.at("name").get<std::string>();
    o.encoder_channels = j.at("encoder_channels").get<std::vector<int>>();
    o.embedding = j.at("embedding").get<int>();
    o.decoder_channels = j.at("decoder_channels").get<std::vector<int>>();
    o.leaky_slope = j.at("leaky_slope").get<float>();
    o.input_scale = j.at("input_scale").get<float>();
    o.input_clamp = j.at("input_clamp").get<float>();
    if (o.encoder_channels.size() != 6 || o.decoder_channels.size() != 6)
      return Error(ErrorKind::Format, "autoencoder options: encoder and decoder need 6 channel counts each");
    return o;
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, std::string("autoencoder options JSON: ") + e.what());
  }
}

}  // namespace prismcad
