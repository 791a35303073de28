// ExtrusionNet: creation, weight files, inference over heads and orientations.
#include "core/net/extrusion_net.h"

#include <sstream>

#include "core/common/atomic_file.h"
#include "core/net/impl.h"

namespace prismcad {

bool cuda_available() { return torch::cuda::is_available(); }

namespace net {

Expected<std::shared_ptr<torch::serialize::InputArchive>> open_archive(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  try {
    auto a = std::make_shared<torch::serialize::InputArchive>();
    std::istringstream in(*bytes);
    a->load_from(in);
    return a;
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, path + ": not a torch archive (" + std::string(e.what()).substr(0, 200) + ")");
  }
}

Status save_archive(torch::serialize::OutputArchive& a, const std::string& path) {
  try {
    std::ostringstream out;
    a.save_to(out);
    return write_file_atomic(path, out.str());
  } catch (const std::exception& e) {
    return Error(ErrorKind::Io, path + ": " + std::string(e.what()).substr(0, 200));
  }
}

std::string read_string(torch::serialize::InputArchive& a, const std::string& key) {
  c10::IValue v;
  if (a.try_read(key, v) && v.isString()) return v.toStringRef();
  return "";
}

void write_training_state(torch::serialize::OutputArchive& a, torch::optim::Adam& adam, int64_t step,
                          const std::string& source_state) {
  torch::serialize::OutputArchive optim;
  adam.save(optim);
  a.write("optimizer", optim);
  a.write("step", c10::IValue(step));
  {
    auto gen = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(gen.mutex());
    a.write("rng", gen.get_state());
  }
  a.write("source_state", c10::IValue(source_state));
}

Status read_training_state(torch::serialize::InputArchive& a, const std::string& path, torch::optim::Adam& adam,
                           int64_t* step, std::string* source_state) {
  torch::serialize::InputArchive optim;
  if (!a.try_read("optimizer", optim))
    return Error(ErrorKind::Format, path + ": no optimiser state (a weights file, not a checkpoint?)");
  adam.load(optim);
  c10::IValue s;
  if (!a.try_read("step", s) || !s.isInt()) return Error(ErrorKind::Format, path + ": no step");
  *step = s.toInt();
  c10::IValue rng;
  if (a.try_read("rng", rng) && rng.isTensor()) {
    auto gen = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(gen.mutex());
    gen.set_state(rng.toTensor());
  }
  if (source_state) *source_state = read_string(a, "source_state");
  return {};
}

void set_learning_rate(torch::optim::Adam& adam, double lr) {
  for (auto& g : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
}

}  // namespace net

Expected<ExtrusionNet> ExtrusionNet::create(const ExtrusionNetOptions& opt, uint64_t seed, const DeviceOptions& dev) {
  try {
    auto impl = std::make_shared<Impl>();
    impl->opt = opt;
    impl->device = net::make_device(dev);
    torch::manual_seed(seed);
    impl->model = net::ExtrusionModel(opt);
    impl->model->to(impl->device);
    return ExtrusionNet(impl);
  } catch (const std::exception& e) {
    return Error(ErrorKind::InvalidValue, std::string("creating the extrusion network: ") + e.what());
  }
}

Expected<ExtrusionNet> ExtrusionNet::load(const std::string& path, const DeviceOptions& dev) {
  auto a = net::open_archive(path);
  if (!a) return a.error();
  if (net::read_string(**a, "format") != net::kExtrusionFormat)
    return Error(ErrorKind::Format, path + ": not an extrusion network weights file or checkpoint");
  auto opt = ExtrusionNetOptions::from_json(net::read_string(**a, "options"));
  if (!opt) return opt.error().context(path);
  auto net = create(*opt, 0, dev);
  if (!net) return net.error();
  try {
    if (auto err = net::read_module(**a, *net->impl().model, "model/"); !err.empty())
      return Error(ErrorKind::Format, path + ": " + err);
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, path + ": " + e.what());
  }
  return net;
}

Status ExtrusionNet::save(const std::string& path, bool fp16) const {
  try {
    torch::serialize::OutputArchive a;
    a.write("format", c10::IValue(std::string(net::kExtrusionFormat)));
    a.write("options", c10::IValue(impl_->opt.to_json()));
    net::write_module(a, *impl_->model, "model/", fp16);
    return net::save_archive(a, path);
  } catch (const std::exception& e) {
    return Error(ErrorKind::Io, path + ": " + e.what());
  }
}

const ExtrusionNetOptions& ExtrusionNet::options() const { return impl_->opt; }

int64_t ExtrusionNet::parameter_count() const {
  int64_t n = 0;
  for (const auto& p : impl_->model->parameters()) n += p.numel();
  return n;
}

Expected<std::vector<float>> ExtrusionNet::encode(const Grid3f& sdf) const {
  if (sdf.dims() != std::array<int, 3>{64, 64, 64}) return Error(ErrorKind::InvalidValue, "encode: input must be 64³");
  try {
    torch::InferenceMode guard;
    auto x = net::to_tensor(sdf.data(), {1, 64, 64, 64}, impl_->device);
    auto z = impl_->model->encode(x).to(torch::kCPU).contiguous();
    return std::vector<float>(z.data_ptr<float>(), z.data_ptr<float>() + z.numel());
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("encode: ") + e.what());
  }
}

Expected<std::vector<HeadResult>> ExtrusionNet::evaluate(const Grid3f& sdf, const std::vector<Orientation>& orientations,
                                                         const EvaluateOptions& opts) const {
  if (sdf.dims() != std::array<int, 3>{64, 64, 64})
    return Error(ErrorKind::InvalidValue, "evaluate: the canonical input must be 64³, got " + std::to_string(sdf.nx()) +
                                              "x" + std::to_string(sdf.ny()) + "x" + std::to_string(sdf.nz()));
  if (orientations.empty()) return Error(ErrorKind::InvalidValue, "evaluate: no orientations given");
  std::vector<int> heads = opts.heads;
  if (heads.empty())
    for (int r = 0; r < recipe_count(); ++r) heads.push_back(r);
  for (int r : heads)
    if (r < 0 || r >= recipe_count()) return Error(ErrorKind::InvalidValue, "evaluate: head " + std::to_string(r) + " out of range");
  const int64_t O = int64_t(orientations.size());
  const size_t V = size_t(64) * 64 * 64;
  try {
    torch::InferenceMode guard;
    std::vector<float> buf(size_t(O) * V);
    for (int64_t o = 0; o < O; ++o) {
      Grid3f g = to_recipe_frame(sdf, orientations[size_t(o)]);
      std::copy(g.data(), g.data() + V, buf.begin() + o * int64_t(V));
    }
    auto input = net::to_tensor(buf.data(), {O, 64, 64, 64}, impl_->device);
    auto inside = (input < 0).reshape({O, int64_t(V)});
    auto target = (~inside).to(torch::kFloat).unsqueeze(2);  // T̂, [O, V, 1]
    auto inside_count = inside.sum(1).to(torch::kFloat);
    auto z = impl_->model->encode(input);
    std::vector<HeadResult> out(size_t(O) * heads.size());
    for (size_t hi = 0; hi < heads.size(); ++hi) {
      const int r = heads[hi];
      const int n = recipe_at(r).num_extrusions();
      net::HeadTensors h = impl_->model->head(z, r);
      // BCE with logits against a binary target: softplus(x) - x * y, summed with one fused pass each.
      auto x = h.phi.reshape({O, int64_t(V)});
      auto bce = (torch::softplus(x).sum(1) - torch::bmm(x.unsqueeze(1), target).view({O})) / double(V);
      auto pred = x < 0;
      auto inter = (pred & inside).sum(1).to(torch::kFloat);
      auto uni = pred.sum(1).to(torch::kFloat) + inside_count - inter;
      auto iou = torch::where(uni > 0, inter / uni.clamp_min(1), torch::ones_like(uni));
      auto bce_c = bce.to(torch::kCPU), iou_c = iou.to(torch::kCPU);
      auto phi_c = opts.keep_phi ? h.phi.to(torch::kCPU).contiguous() : torch::Tensor();
      auto prof_c = opts.keep_profiles ? h.profiles.to(torch::kCPU).contiguous() : torch::Tensor();
      auto st_c = h.starts.to(torch::kCPU).contiguous(), en_c = h.ends.to(torch::kCPU).contiguous();
      for (int64_t o = 0; o < O; ++o) {
        HeadResult& res = out[size_t(o) * heads.size() + hi];
        res.recipe = r;
        res.orientation = int(o);
        res.orient = orientations[size_t(o)];
        res.bce = bce_c[o].item<float>();
        res.iou = iou_c[o].item<float>();
        if (opts.keep_phi) {
          res.phi = Grid3f(64, 64, 64);
          const float* p = phi_c.data_ptr<float>() + o * int64_t(V);
          std::copy(p, p + V, res.phi.data());
        }
        for (int e = 0; e < n; ++e) {
          if (opts.keep_profiles) {
            Grid2f im(128, 128);
            im.set_origin({0.25, 0.25});
            im.set_spacing(0.5);
            const float* p = prof_c.data_ptr<float>() + (o * n + e) * 128 * 128;
            std::copy(p, p + 128 * 128, im.data());
            res.profiles.push_back(std::move(im));
          }
          const float* s = st_c.data_ptr<float>() + (o * n + e) * 64;
          const float* en = en_c.data_ptr<float>() + (o * n + e) * 64;
          res.starts.emplace_back(s, s + 64);
          res.ends.emplace_back(en, en + 64);
        }
      }
    }
    return out;
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("evaluate: ") + std::string(e.what()).substr(0, 300));
  }
}

Expected<Grid3f> assemble_phi_torch(const Recipe& recipe, const std::vector<Grid2f>& profiles,
                                    const std::vector<std::vector<float>>& starts,
                                    const std::vector<std::vector<float>>& ends, float w) {
  const int64_t n = recipe.num_extrusions();
  if (int64_t(profiles.size()) != n || int64_t(starts.size()) != n || int64_t(ends.size()) != n)
    return Error(ErrorKind::InvalidValue, std::string("assemble_phi_torch: recipe ") + recipe.id + " needs " +
                                              std::to_string(n) + " profiles, starts and ends");
  std::vector<float> p, s, e;
  for (int64_t i = 0; i < n; ++i) {
    if (profiles[i].size() != 128 * 128 || starts[i].size() != 64 || ends[i].size() != 64)
      return Error(ErrorKind::InvalidValue, "assemble_phi_torch: extrusion " + std::to_string(i) + " has wrong sizes");
    p.insert(p.end(), profiles[i].values().begin(), profiles[i].values().end());
    s.insert(s.end(), starts[i].begin(), starts[i].end());
    e.insert(e.end(), ends[i].begin(), ends[i].end());
  }
  try {
    torch::InferenceMode guard;
    torch::Device cpu(torch::kCPU);
    auto phi = net::assemble(recipe, net::to_tensor(p.data(), {1, n, 128, 128}, cpu), net::to_tensor(s.data(), {1, n, 64}, cpu),
                             net::to_tensor(e.data(), {1, n, 64}, cpu), w)
                   .contiguous();
    Grid3f g(64, 64, 64);
    std::copy(phi.data_ptr<float>(), phi.data_ptr<float>() + g.size(), g.data());
    return g;
  } catch (const std::exception& ex) {
    return Error(ErrorKind::Generic, std::string("assemble_phi_torch: ") + ex.what());
  }
}

Expected<double> bce_with_logits(const std::vector<float>& logits, const std::vector<float>& targets) {
  if (logits.size() != targets.size() || logits.empty())
    return Error(ErrorKind::InvalidValue, "bce_with_logits: logits and targets must have the same non-zero size");
  try {
    torch::Device cpu(torch::kCPU);
    auto x = net::to_tensor(logits.data(), {int64_t(logits.size())}, cpu);
    auto y = net::to_tensor(targets.data(), {int64_t(targets.size())}, cpu);
    return torch::binary_cross_entropy_with_logits(x, y).item<double>();
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, std::string("bce_with_logits: ") + e.what());
  }
}

}  // namespace prismcad
