// ExtrusionTrainer: Adam steps, validation loss, checkpoints with exact resume.
#include "core/net/trainer.h"

#include <ATen/CPUGeneratorImpl.h>
#include <cmath>

#include "core/net/impl.h"

namespace prismcad {

struct ExtrusionTrainer::Impl {
  std::shared_ptr<ExtrusionNet::Impl> net;
  std::unique_ptr<torch::optim::Adam> adam;
  TrainerOptions opt;
  int64_t step = 0;
};

namespace {

Expected<net::BatchTensors> make_batch(const std::vector<Sample>& batch, torch::Device dev) {
  if (batch.empty()) return Error(ErrorKind::InvalidValue, "empty batch");
  net::BatchTensors b;
  const size_t V = size_t(64) * 64 * 64;
  std::vector<float> in(batch.size() * V), tg(batch.size() * V);
  for (size_t i = 0; i < batch.size(); ++i) {
    const Sample& s = batch[i];
    if (Status v = validate_sample(s); !v) return v.error().context("batch sample " + std::to_string(i));
    std::copy(s.input_sdf.data(), s.input_sdf.data() + V, in.begin() + i * V);
    for (size_t k = 0; k < V; ++k) tg[i * V + k] = s.target[k] ? 0.0f : 1.0f;
    b.recipe.push_back(s.recipe);
    const int64_t n = int64_t(s.profiles.size());
    std::vector<float> p, st, en;
    for (int64_t e = 0; e < n; ++e) {
      p.insert(p.end(), s.profiles[e].values().begin(), s.profiles[e].values().end());
      st.insert(st.end(), s.starts[e].begin(), s.starts[e].end());
      en.insert(en.end(), s.ends[e].begin(), s.ends[e].end());
    }
    b.profiles.push_back(net::to_tensor(p.data(), {n, 128, 128}, dev));
    b.starts.push_back(net::to_tensor(st.data(), {n, 64}, dev));
    b.ends.push_back(net::to_tensor(en.data(), {n, 64}, dev));
  }
  const int64_t B = int64_t(batch.size());
  b.input = net::to_tensor(in.data(), {B, 64, 64, 64}, dev);
  b.target = net::to_tensor(tg.data(), {B, 64, 64, 64}, dev);
  return b;
}

LossBreakdown breakdown(const net::LossTensors& L, int n) {
  LossBreakdown r;
  r.total = L.total.item<double>();
  r.vox = L.vox.item<double>();
  r.profile = L.profile.item<double>();
  r.start = L.start.item<double>();
  r.end = L.end.item<double>();
  r.samples = n;
  return r;
}

std::shared_ptr<ExtrusionTrainer::Impl> make_impl(const ExtrusionNet& n, const TrainerOptions& opt) {
  auto impl = std::make_shared<ExtrusionTrainer::Impl>();
  impl->net = n.shared_impl();
  impl->opt = opt;
  impl->adam = std::make_unique<torch::optim::Adam>(impl->net->model->parameters(),
                                                    torch::optim::AdamOptions(opt.learning_rate));
  return impl;
}

}  // namespace

Expected<ExtrusionTrainer> ExtrusionTrainer::create(const ExtrusionNetOptions& netopt, const TrainerOptions& opt) {
  auto n = opt.init_weights.empty() ? ExtrusionNet::create(netopt, opt.seed, opt.device)
                                    : ExtrusionNet::load(opt.init_weights, opt.device);
  if (!n) return n.error();
  try {
    return ExtrusionTrainer(make_impl(*n, opt));
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("creating the trainer: ") + e.what());
  }
}

Expected<ExtrusionTrainer> ExtrusionTrainer::resume(const std::string& path, const TrainerOptions& opt,
                                                    std::string* source_state) {
  auto n = ExtrusionNet::load(path, opt.device);
  if (!n) return n.error();
  auto a = net::open_archive(path);
  if (!a) return a.error();
  try {
    auto impl = make_impl(*n, opt);
    if (Status st = net::read_training_state(**a, path, *impl->adam, &impl->step, source_state); !st) return st.error();
    return ExtrusionTrainer(impl);
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, path + ": " + std::string(e.what()).substr(0, 300));
  }
}

Expected<LossBreakdown> ExtrusionTrainer::train_step(const std::vector<Sample>& batch) {
  try {
    auto b = make_batch(batch, impl_->net->device);
    if (!b) return b.error();
    impl_->net->model->train();
    impl_->adam->zero_grad();
    net::LossTensors L = net::extrusion_loss(impl_->net->model, *b);
    L.total.backward();
    impl_->adam->step();
    ++impl_->step;
    return breakdown(L, int(batch.size()));
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("train step: ") + std::string(e.what()).substr(0, 300));
  }
}

Expected<LossBreakdown> ExtrusionTrainer::evaluate(const std::vector<Sample>& batch) const {
  try {
    auto b = make_batch(batch, impl_->net->device);
    if (!b) return b.error();
    torch::NoGradGuard ng;
    impl_->net->model->eval();
    net::LossTensors L = net::extrusion_loss(impl_->net->model, *b);
    return breakdown(L, int(batch.size()));
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("validation: ") + std::string(e.what()).substr(0, 300));
  }
}

Status ExtrusionTrainer::save_checkpoint(const std::string& path, const std::string& source_state) const {
  try {
    torch::serialize::OutputArchive a;
    a.write("format", c10::IValue(std::string(net::kExtrusionFormat)));
    a.write("options", c10::IValue(impl_->net->opt.to_json()));
    net::write_module(a, *impl_->net->model, "model/", /*fp16=*/false);
    net::write_training_state(a, *impl_->adam, int64_t(impl_->step), source_state);
    return net::save_archive(a, path);
  } catch (const std::exception& e) {
    return Error(ErrorKind::Io, path + ": " + std::string(e.what()).substr(0, 300));
  }
}

int64_t ExtrusionTrainer::step() const { return impl_->step; }

void ExtrusionTrainer::set_learning_rate(double lr) { net::set_learning_rate(*impl_->adam, lr); }

double scheduled_learning_rate(int64_t step, double base, double final_rate, int64_t decay_start, int64_t total_steps) {
  if (decay_start <= 0 || decay_start >= total_steps || step < decay_start) return base;
  if (step >= total_steps) return final_rate;
  const double t = double(step - decay_start) / double(total_steps - decay_start);
  return final_rate + (base - final_rate) * 0.5 * (1.0 + std::cos(M_PI * t));
}

ExtrusionNet ExtrusionTrainer::net() const { return ExtrusionNet(impl_->net); }

}  // namespace prismcad
