// The 2D profile autoencoder and its trainer.
#include "core/net/profile_autoencoder.h"

#include <ATen/CPUGeneratorImpl.h>

#include "core/net/impl.h"

namespace prismcad {

Expected<ProfileAutoencoder> ProfileAutoencoder::create(const ProfileAutoencoderOptions& opt, uint64_t seed,
                                                        const DeviceOptions& dev) {
  try {
    auto impl = std::make_shared<Impl>();
    impl->opt = opt;
    impl->device = net::make_device(dev);
    torch::manual_seed(seed);
    impl->model = net::ProfileAE(opt);
    impl->model->to(impl->device);
    return ProfileAutoencoder(impl);
  } catch (const std::exception& e) {
    return Error(ErrorKind::InvalidValue, std::string("creating the profile autoencoder: ") + e.what());
  }
}

Expected<ProfileAutoencoder> ProfileAutoencoder::load(const std::string& path, const DeviceOptions& dev) {
  auto a = net::open_archive(path);
  if (!a) return a.error();
  if (net::read_string(**a, "format") != net::kProfileFormat)
    return Error(ErrorKind::Format, path + ": not a profile autoencoder weights file or checkpoint");
  auto opt = ProfileAutoencoderOptions::from_json(net::read_string(**a, "options"));
  if (!opt) return opt.error().context(path);
  auto ae = create(*opt, 0, dev);
  if (!ae) return ae.error();
  try {
    if (auto err = net::read_module(**a, *ae->impl().model, "model/"); !err.empty())
      return Error(ErrorKind::Format, path + ": " + err);
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, path + ": " + e.what());
  }
  return ae;
}

Status ProfileAutoencoder::save(const std::string& path, bool fp16) const {
  try {
    torch::serialize::OutputArchive a;
    a.write("format", c10::IValue(std::string(net::kProfileFormat)));
    a.write("options", c10::IValue(impl_->opt.to_json()));
    net::write_module(a, *impl_->model, "model/", fp16);
    return net::save_archive(a, path);
  } catch (const std::exception& e) {
    return Error(ErrorKind::Io, path + ": " + e.what());
  }
}

const ProfileAutoencoderOptions& ProfileAutoencoder::options() const { return impl_->opt; }

int64_t ProfileAutoencoder::parameter_count() const {
  int64_t n = 0;
  for (const auto& p : impl_->model->parameters()) n += p.numel();
  return n;
}

Expected<std::vector<std::vector<float>>> ProfileAutoencoder::encode(const std::vector<Grid2f>& images) const {
  std::vector<float> buf;
  for (const Grid2f& g : images) {
    if (g.nu() != 128 || g.nv() != 128) return Error(ErrorKind::InvalidValue, "profile encoder: images must be 128²");
    buf.insert(buf.end(), g.values().begin(), g.values().end());
  }
  if (images.empty()) return std::vector<std::vector<float>>{};
  try {
    torch::InferenceMode guard;
    auto z = impl_->model->encode(net::to_tensor(buf.data(), {int64_t(images.size()), 128, 128}, impl_->device))
                 .to(torch::kCPU)
                 .contiguous();
    std::vector<std::vector<float>> out;
    const int64_t E = z.size(1);
    for (int64_t i = 0; i < z.size(0); ++i) out.emplace_back(z.data_ptr<float>() + i * E, z.data_ptr<float>() + (i + 1) * E);
    return out;
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("profile encoder: ") + e.what());
  }
}

Expected<std::vector<Grid2f>> ProfileAutoencoder::decode(const std::vector<std::vector<float>>& emb) const {
  const size_t E = size_t(impl_->opt.embedding);
  std::vector<float> buf;
  for (const auto& e : emb) {
    if (e.size() != E) return Error(ErrorKind::InvalidValue, "profile decoder: embeddings must have " + std::to_string(E) + " floats");
    buf.insert(buf.end(), e.begin(), e.end());
  }
  if (emb.empty()) return std::vector<Grid2f>{};
  try {
    torch::InferenceMode guard;
    auto x = impl_->model->decode(net::to_tensor(buf.data(), {int64_t(emb.size()), int64_t(E)}, impl_->device))
                 .to(torch::kCPU)
                 .contiguous();
    std::vector<Grid2f> out;
    for (size_t i = 0; i < emb.size(); ++i) {
      Grid2f g(128, 128);
      std::copy(x.data_ptr<float>() + i * 128 * 128, x.data_ptr<float>() + (i + 1) * 128 * 128, g.data());
      out.push_back(std::move(g));
    }
    return out;
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("profile decoder: ") + e.what());
  }
}

// ---- trainer ----
struct ProfileTrainer::Impl {
  std::shared_ptr<ProfileAutoencoder::Impl> ae;
  std::unique_ptr<torch::optim::Adam> adam;
  int64_t step = 0;
};

namespace {

std::shared_ptr<ProfileTrainer::Impl> make_impl(const ProfileAutoencoder& ae, const TrainerOptions& opt) {
  auto impl = std::make_shared<ProfileTrainer::Impl>();
  impl->ae = ae.shared_impl();
  impl->adam = std::make_unique<torch::optim::Adam>(impl->ae->model->parameters(), torch::optim::AdamOptions(opt.learning_rate));
  return impl;
}

Expected<torch::Tensor> profile_loss(ProfileAutoencoder::Impl& ae, const std::vector<ProfileSample>& batch) {
  if (batch.empty()) return Error(ErrorKind::InvalidValue, "empty batch");
  std::vector<float> sdf, mask;
  for (const ProfileSample& s : batch) {
    if (s.sdf.size() != 128 * 128 || s.mask.size() != 128 * 128)
      return Error(ErrorKind::InvalidValue, "profile sample: sdf and mask must be 128²");
    sdf.insert(sdf.end(), s.sdf.values().begin(), s.sdf.values().end());
    mask.insert(mask.end(), s.mask.values().begin(), s.mask.values().end());
  }
  const int64_t B = int64_t(batch.size());
  auto x = net::to_tensor(sdf.data(), {B, 128, 128}, ae.device);
  auto y = net::to_tensor(mask.data(), {B, 1, 128, 128}, ae.device);
  return torch::binary_cross_entropy_with_logits(ae.model->decode(ae.model->encode(x)), y);
}

LossBreakdown as_breakdown(double v, int n) {
  LossBreakdown r;
  r.total = r.profile = v;
  r.samples = n;
  return r;
}

}  // namespace

Expected<ProfileTrainer> ProfileTrainer::create(const ProfileAutoencoderOptions& aeopt, const TrainerOptions& opt) {
  auto ae = opt.init_weights.empty() ? ProfileAutoencoder::create(aeopt, opt.seed, opt.device)
                                     : ProfileAutoencoder::load(opt.init_weights, opt.device);
  if (!ae) return ae.error();
  return ProfileTrainer(make_impl(*ae, opt));
}

Expected<ProfileTrainer> ProfileTrainer::resume(const std::string& path, const TrainerOptions& opt, std::string* source_state) {
  auto ae = ProfileAutoencoder::load(path, opt.device);
  if (!ae) return ae.error();
  auto a = net::open_archive(path);
  if (!a) return a.error();
  try {
    auto impl = make_impl(*ae, opt);
    if (Status st = net::read_training_state(**a, path, *impl->adam, &impl->step, source_state); !st) return st.error();
    return ProfileTrainer(impl);
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, path + ": " + std::string(e.what()).substr(0, 300));
  }
}

Expected<LossBreakdown> ProfileTrainer::train_step(const std::vector<ProfileSample>& batch) {
  try {
    impl_->ae->model->train();
    impl_->adam->zero_grad();
    auto L = profile_loss(*impl_->ae, batch);
    if (!L) return L.error();
    L->backward();
    impl_->adam->step();
    ++impl_->step;
    return as_breakdown(L->item<double>(), int(batch.size()));
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("2D train step: ") + std::string(e.what()).substr(0, 300));
  }
}

Expected<LossBreakdown> ProfileTrainer::evaluate(const std::vector<ProfileSample>& batch) const {
  try {
    torch::NoGradGuard ng;
    impl_->ae->model->eval();
    auto L = profile_loss(*impl_->ae, batch);
    if (!L) return L.error();
    return as_breakdown(L->item<double>(), int(batch.size()));
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("2D validation: ") + std::string(e.what()).substr(0, 300));
  }
}

Status ProfileTrainer::save_checkpoint(const std::string& path, const std::string& source_state) const {
  try {
    torch::serialize::OutputArchive a;
    a.write("format", c10::IValue(std::string(net::kProfileFormat)));
    a.write("options", c10::IValue(impl_->ae->opt.to_json()));
    net::write_module(a, *impl_->ae->model, "model/", false);
    net::write_training_state(a, *impl_->adam, int64_t(impl_->step), source_state);
    return net::save_archive(a, path);
  } catch (const std::exception& e) {
    return Error(ErrorKind::Io, path + ": " + std::string(e.what()).substr(0, 300));
  }
}

int64_t ProfileTrainer::step() const { return impl_->step; }

void ProfileTrainer::set_learning_rate(double lr) { net::set_learning_rate(*impl_->adam, lr); }

ProfileAutoencoder ProfileTrainer::autoencoder() const { return ProfileAutoencoder(impl_->ae); }

}  // namespace prismcad
