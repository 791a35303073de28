// Torch modules, differentiable assembly and losses (see modules.h and README.md).
#include "core/net/modules.h"

#include <map>
#include <stdexcept>

namespace prismcad {
namespace net {

namespace F = torch::nn::functional;

VoxelEncoderImpl::VoxelEncoderImpl(const ExtrusionNetOptions& o) {
  const auto& c = o.encoder_channels;
  int in = 1;
  int side = 64;
  for (size_t i = 0; i < c.size(); ++i) {
    const int stride = (i == 0 && !o.strided_first_layer) ? 1 : 2;
    convs.push_back(register_module("conv" + std::to_string(i),
                                    torch::nn::Conv3d(torch::nn::Conv3dOptions(in, c[i], 3).stride(stride).padding(1))));
    in = c[i];
    side /= stride;
  }
  fc = register_module("fc", torch::nn::Linear(int64_t(in) * side * side * side, o.embedding));
}

torch::Tensor VoxelEncoderImpl::forward(torch::Tensor x) {
  x = convs[0]->forward(x);
  for (size_t i = 1; i < convs.size(); ++i) x = convs[i]->forward(torch::relu(x));
  return fc->forward(torch::relu(x.flatten(1)));
}

OpDecoderImpl::OpDecoderImpl(const ExtrusionNetOptions& o, int n_) : n(n_) {
  l1 = register_module("l1", torch::nn::Linear(o.embedding, o.op_hidden));
  l2 = register_module("l2", torch::nn::Linear(o.op_hidden, o.op_hidden));
  l3 = register_module("l3", torch::nn::Linear(o.op_hidden, int64_t(o.embedding) * n));
}

torch::Tensor OpDecoderImpl::forward(torch::Tensor z) {
  auto h = torch::relu(l3->forward(torch::relu(l2->forward(torch::relu(l1->forward(z))))));
  return h.view({z.size(0), n, -1});
}

Decoder2dImpl::Decoder2dImpl(int in_channels, const std::vector<int>& c) {
  using O = torch::nn::ConvTranspose2dOptions;
  std::vector<int> outs = c;
  outs.push_back(1);
  int in = in_channels;
  for (size_t i = 0; i < outs.size(); ++i) {
    O opt = (i == 0) ? O(in, outs[i], 1) : O(in, outs[i], 4).stride(2).padding(i == 1 ? 0 : 1);
    layers.push_back(register_module("t" + std::to_string(i), torch::nn::ConvTranspose2d(opt)));
    in = outs[i];
  }
}

torch::Tensor Decoder2dImpl::forward(torch::Tensor e) {
  auto x = e.view({e.size(0), e.size(1), 1, 1});
  for (size_t i = 0; i < layers.size(); ++i) {
    x = layers[i]->forward(x);
    if (i + 1 < layers.size()) x = torch::relu(x);
  }
  return x;
}

EnvelopeDecoderImpl::EnvelopeDecoderImpl(int in_channels, const std::vector<int>& c) {
  using O = torch::nn::ConvTranspose1dOptions;
  std::vector<int> outs = c;
  outs.push_back(2);
  int in = in_channels;
  for (size_t i = 0; i < outs.size(); ++i) {
    O opt = (i == 0) ? O(in, outs[i], 1) : (i == 1) ? O(in, outs[i], 4) : O(in, outs[i], 4).stride(2).padding(1);
    layers.push_back(register_module("t" + std::to_string(i), torch::nn::ConvTranspose1d(opt)));
    in = outs[i];
  }
}

torch::Tensor EnvelopeDecoderImpl::forward(torch::Tensor e) {
  auto x = e.view({e.size(0), e.size(1), 1});
  for (size_t i = 0; i < layers.size(); ++i) {
    x = layers[i]->forward(x);
    if (i + 1 < layers.size()) x = torch::relu(x);
  }
  return x;
}

ExtrusionModelImpl::ExtrusionModelImpl(const ExtrusionNetOptions& o) : opt(o) {
  encoder = register_module("encoder", VoxelEncoder(o));
  op_decoders = register_module("op_decoders", torch::nn::ModuleList());
  for (const Recipe& r : all_recipes()) op_decoders->push_back(OpDecoder(o, r.num_extrusions()));
  to_image = register_module("to_image", torch::nn::Linear(o.embedding, o.image_embedding));
  decoder2d = register_module("decoder2d", Decoder2d(o.image_embedding, o.decoder2d_channels));
  envelope = register_module("envelope", EnvelopeDecoder(o.embedding, o.envelope_channels));
}

torch::Tensor ExtrusionModelImpl::encode(torch::Tensor sdf) {
  auto x = torch::clamp(sdf * opt.input_scale, -opt.input_clamp, opt.input_clamp).unsqueeze(1);
  return encoder->forward(x);
}

HeadTensors ExtrusionModelImpl::head(torch::Tensor z, int recipe) {
  const Recipe& r = recipe_at(recipe);
  const int64_t b = z.size(0), n = r.num_extrusions();
  auto e = op_decoders[size_t(recipe)]->as<OpDecoderImpl>()->forward(z);  // [b, n, E]
  auto flat = e.reshape({b * n, e.size(2)});
  HeadTensors h;
  h.profiles = decoder2d->forward(to_image->forward(flat)).view({b, n, 128, 128});
  auto env = envelope->forward(flat).view({b, n, 2, 64});
  std::vector<torch::Tensor> arrays;
  for (const EnvelopeArraySpec& a : r.arrays) arrays.push_back(env.select(1, a.extrusion).select(1, int64_t(a.side)));
  h.arrays = torch::stack(arrays, 1);
  std::vector<torch::Tensor> s, en;
  for (const ExtrusionSpec& x : r.extrusions) {
    s.push_back(h.arrays.select(1, x.start.array) * x.start.sign);
    en.push_back(h.arrays.select(1, x.end.array) * x.end.sign);
  }
  h.starts = torch::stack(s, 1);
  h.ends = torch::stack(en, 1);
  h.phi = assemble(r, h.profiles, h.starts, h.ends, opt.downsample_weight);
  return h;
}

torch::Tensor downsample(torch::Tensor profiles, float w) {
  auto weight = torch::full({1, 1, 3, 3}, w, profiles.options());
  auto x = profiles.unsqueeze(1);
  return F::conv2d(x, weight, F::Conv2dFuncOptions().stride(2).padding(1)).squeeze(1);
}

torch::Tensor assemble(const Recipe& r, torch::Tensor profiles, torch::Tensor starts, torch::Tensor ends, float w) {
  const int64_t b = profiles.size(0), n = profiles.size(1);
  auto small = downsample(profiles.reshape({b * n, profiles.size(2), profiles.size(3)}), w).view({b, n, 64, 64});
  auto env = torch::maximum(starts, ends);  // [b, n, 64]
  torch::Tensor phi;
  for (int64_t i = 0; i < n; ++i) {
    auto p = small.select(1, i);   // [b, u, v]
    auto a = env.select(1, i);     // [b, w]
    torch::Tensor f;
    switch (r.extrusions[size_t(i)].axis) {
      case Axis::Z:  // (x, y, z) = (u, v, w)
        f = torch::maximum(p.unsqueeze(3), a.view({b, 1, 1, 64}));
        break;
      case Axis::X:  // (x, y, z) = (w, u, v)
        f = torch::maximum(p.unsqueeze(1), a.view({b, 64, 1, 1}));
        break;
      case Axis::Y:  // (x, y, z) = (v, w, u): p[b, z, x] -> [b, x, 1, z]
        f = torch::maximum(p.transpose(1, 2).unsqueeze(2), a.view({b, 1, 64, 1}));
        break;
    }
    if (i == 0) {
      phi = f;
      continue;
    }
    switch (r.extrusions[size_t(i)].op) {
      case BoolOp::New:
      case BoolOp::Join: phi = torch::minimum(phi, f); break;
      case BoolOp::Cut: phi = torch::maximum(phi, -f); break;
      case BoolOp::Intersect: phi = torch::maximum(phi, f); break;
    }
  }
  return phi;
}

ProfileAEImpl::ProfileAEImpl(const ProfileAutoencoderOptions& o) : opt(o) {
  int in = 1;
  for (size_t i = 0; i < o.encoder_channels.size(); ++i) {
    convs.push_back(register_module(
        "conv" + std::to_string(i),
        torch::nn::Conv2d(torch::nn::Conv2dOptions(in, o.encoder_channels[i], 4).stride(2).padding(1))));
    in = o.encoder_channels[i];
  }
  fc = register_module("fc", torch::nn::Linear(int64_t(in) * 2 * 2, o.embedding));
  decoder = register_module("decoder", Decoder2d(o.embedding, o.decoder_channels));
}

torch::Tensor ProfileAEImpl::encode(torch::Tensor sdf) {
  auto x = torch::clamp(sdf * opt.input_scale, -opt.input_clamp, opt.input_clamp).unsqueeze(1);
  for (auto& c : convs) x = F::leaky_relu(c->forward(x), F::LeakyReLUFuncOptions().negative_slope(opt.leaky_slope));
  return fc->forward(x.flatten(1));
}

torch::Tensor ProfileAEImpl::decode(torch::Tensor e) { return decoder->forward(e); }

torch::Device make_device(const DeviceOptions& d) {
  if (d.threads > 0) torch::set_num_threads(d.threads);
  // Denormal floats appear in trained weights' gradients and slow x86 arithmetic by orders of magnitude.
  at::globalContext().setFlushDenormal(true);
  at::globalContext().setUserEnabledMkldnn(d.onednn);
  if (d.device.rfind("cuda", 0) == 0) {
    if (!torch::cuda::is_available()) throw std::runtime_error("device '" + d.device + "' requested but CUDA is not available");
    return torch::Device(d.device);
  }
  if (d.device != "cpu") throw std::runtime_error("unknown device '" + d.device + "' (expected cpu or cuda)");
  return torch::Device(torch::kCPU);
}

torch::Tensor to_tensor(const float* data, std::vector<int64_t> shape, torch::Device device) {
  return torch::from_blob(const_cast<float*>(data), shape, torch::kFloat).clone().to(device);
}

LossTensors extrusion_loss(ExtrusionModel& model, const BatchTensors& b) {
  const int64_t B = b.input.size(0);
  auto z = model->encode(b.input);
  std::map<int, std::vector<int64_t>> groups;
  for (int64_t i = 0; i < B; ++i) groups[b.recipe[size_t(i)]].push_back(i);
  auto zero = torch::zeros({}, b.input.options());
  LossTensors L{zero, zero, zero, zero, zero};
  for (auto& [recipe, idx] : groups) {
    auto index = torch::tensor(idx, torch::TensorOptions().dtype(torch::kLong)).to(b.input.device());
    HeadTensors h = model->head(z.index_select(0, index), recipe);
    std::vector<torch::Tensor> P, S, E;
    for (int64_t i : idx) {
      P.push_back(b.profiles[size_t(i)]);
      S.push_back(b.starts[size_t(i)]);
      E.push_back(b.ends[size_t(i)]);
    }
    const double wgt = double(idx.size()) / double(B);
    auto vox = torch::binary_cross_entropy_with_logits(h.phi, b.target.index_select(0, index));
    auto prof = torch::binary_cross_entropy_with_logits(h.profiles, torch::stack(P));
    auto st = torch::binary_cross_entropy_with_logits(h.starts, torch::stack(S));
    auto en = torch::binary_cross_entropy_with_logits(h.ends, torch::stack(E));
    L.vox = L.vox + vox * wgt;
    L.profile = L.profile + prof * wgt;
    L.start = L.start + st * wgt;
    L.end = L.end + en * wgt;
  }
  L.total = L.vox + L.profile + L.start + L.end;
  return L;
}

void write_module(torch::serialize::OutputArchive& a, torch::nn::Module& m, const std::string& prefix, bool fp16) {
  for (const auto& p : m.named_parameters(true)) {
    auto t = p.value().detach().to(torch::kCPU);
    a.write(prefix + p.key(), fp16 ? t.to(torch::kHalf) : t.clone());
  }
  for (const auto& p : m.named_buffers(true)) {
    auto t = p.value().detach().to(torch::kCPU);
    a.write(prefix + p.key(), fp16 ? t.to(torch::kHalf) : t.clone(), /*is_buffer=*/true);
  }
}

std::string read_module(torch::serialize::InputArchive& a, torch::nn::Module& m, const std::string& prefix) {
  torch::NoGradGuard ng;
  auto load = [&](const std::string& key, torch::Tensor dst) -> std::string {
    c10::IValue v;
    if (!a.try_read(prefix + key, v) || !v.isTensor()) return "missing tensor '" + prefix + key + "'";
    auto t = v.toTensor();
    if (t.sizes() != dst.sizes()) return "tensor '" + prefix + key + "' has the wrong shape";
    dst.copy_(t.to(dst.dtype()).to(dst.device()));
    return "";
  };
  for (const auto& p : m.named_parameters(true))
    if (auto err = load(p.key(), p.value()); !err.empty()) return err;
  for (const auto& p : m.named_buffers(true))
    if (auto err = load(p.key(), p.value()); !err.empty()) return err;
  return "";
}

}  // namespace net
}  // namespace prismcad
