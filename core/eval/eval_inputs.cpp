// Expansion, jobs, shards and loading of evaluation inputs: see eval_inputs.h.
#include "core/eval/eval_inputs.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/cad/sequence_build.h"
#include "core/cad/step_read.h"
#include "core/common/atomic_file.h"
#include "core/data/import_cad_json.h"
#include "core/eval/eval_rotation.h"
#include "core/mesh/mesh_io.h"
#include "core/input/load_input.h"
#include "core/mesh/fine_voxelize.h"
#include "core/voxel/normalize.h"
#include "core/voxel/npy_io.h"
#include "core/voxel/occupancy.h"
#include "core/voxel/rounding.h"

namespace fs = std::filesystem;

namespace prismcad {
namespace {

const char* const kInputExtensions[] = {".json", ".step", ".stp", ".npy", ".binvox", ".vti", ".stl", ".obj", ".ply"};

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool known_extension(const fs::path& p) {
  const std::string e = lower(p.extension().string());
  return std::any_of(std::begin(kInputExtensions), std::end(kInputExtensions), [&](const char* k) { return e == k; });
}

void expand_dir(const fs::path& dir, std::vector<std::string>& out) {
  std::vector<fs::path> entries;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) entries.push_back(it->path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& p : entries) {
    const std::string name = p.filename().string();
    if (name.empty() || name[0] == '.') continue;
    if (fs::is_directory(p, ec)) {
      if (is_sample_dir(p.string()))
        out.push_back(p.string());
      else
        expand_dir(p, out);
      continue;
    }
    if (!known_extension(p)) continue;
    if (lower(p.extension().string()) == ".json" && fs::exists(fs::path(p).replace_extension(".npy"), ec)) continue;
    out.push_back(p.string());
  }
}

// The rounding radius a synthetic sample's recipe.json records (0 when absent or unreadable).
double sample_radius(const std::string& dir) {
  auto text = read_file_bytes((fs::path(dir) / "recipe.json").string());
  if (!text) return 0;
  try {
    const auto j = nlohmann::json::parse(*text);
    if (auto it = j.find("rounding_radius"); it != j.end() && it->is_number()) return it->get<double>();
  } catch (const nlohmann::json::exception&) {
  }
  return 0;
}

std::string radius_text(double r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", r);
  return buf;
}

bool is_bare_canonical(const Grid3f& g, int res) {
  return g.nx() == res && g.ny() == res && g.nz() == res && g.origin() == Vec3d{0, 0, 0} && g.spacing() == Vec3d{1, 1, 1};
}

std::string vanishes_message(const std::string& name, int res) {
  return name + ": nothing is inside once voxelized: the part is thinner than a voxel at " + std::to_string(res) +
         "³ (it " + kVanishesAtVoxelization + ")";
}

std::string rounded_away_message(const std::string& name, double radius) {
  return name + ": rounding by " + radius_text(radius) + " voxels " + kRoundedAway;
}

/// Makes the unrounded fine input, or null when there is none to make; called only when needed.
using FineMaker = std::function<Expected<std::shared_ptr<const FineOccupancy>>()>;

/// The FineMaker of a surface: its inside at opt.fine_resolution³ (core/mesh/fine_voxelize.h, with its
/// exact faces), `to_source` mapping the canonical frame onto `mesh`'s. `mesh` must outlive the maker.
FineMaker mesh_fine_maker(const TriMesh& mesh, const CanonicalTransform& to_source, const EvalInputOptions& opt) {
  return [&mesh, to_source, n = opt.fine_resolution]() -> Expected<std::shared_ptr<const FineOccupancy>> {
    auto f = fine_occupancy_from_mesh(mesh, to_source, n);
    if (!f) return f.error();
    return std::make_shared<const FineOccupancy>(std::move(f->fine));
  };
}

/// A grid load_input voxelized in the canonical frame in world units, in voxel units: its values
/// divided by the voxel size, origin 0, spacing 1. Returns the canonical -> world map (voxel centre
/// i + 0.5 is origin + (i + 0.5) * spacing in the source).
CanonicalTransform to_voxel_units(Grid3f& g) {
  const double scale = g.spacing().x;
  const CanonicalTransform to_world{g.origin(), scale, Mat3d::identity()};
  for (float& v : g.values()) v = float(v / scale);
  g.set_origin({0, 0, 0});
  g.set_spacing(1.0);
  return to_world;
}

// Rounds the unrounded canonical SDF `out.target_sdf` into out.input_sdf and fills out.target. With a
// fine input (opt.fine_resolution > 0) `make_fine` gives the unrounded one from the ground truth (a
// surface or a grid finer than 64³; null: only the 64³ grid, whose trilinear inside is used): a thin
// part at rounding 0 gets its 64³ grid from it, and out.fine is set (see eval_inputs.h).
Status finish(EvalInput& out, double radius, const std::string& name, const EvalInputOptions& opt = {},
              const FineMaker& make_fine = nullptr) {
  const bool use_fine = opt.fine_resolution > 0;
  std::shared_ptr<const FineOccupancy> fine;
  bool fine_made = false;
  auto unrounded_fine = [&]() -> Status {
    if (fine_made || !make_fine) return {};
    fine_made = true;
    auto f = make_fine();
    if (!f) return f.error().context(name);
    fine = std::move(*f);
    return {};
  };
  const bool empty = inside_fraction(out.target_sdf) <= 0;
  if (use_fine && (radius <= 0 || empty)) {
    if (auto st = unrounded_fine(); !st) return st;
    if (fine && fine->count() > 0) {
      if (empty && radius > 0)
        return Error(ErrorKind::InvalidValue, rounded_away_message(name, radius) +
                                                  " (the part is thinner than a voxel at " + std::to_string(out.target_sdf.nx()) + "³)");
      const ThinAssessment a = assess_thin(out.target_sdf, *fine, opt.thin);
      if (a.thin) {
        auto g = thin_part_grid(out.target_sdf, *fine, opt.thin);
        if (!g) return g.error().context(name);
        out.target_sdf = std::move(*g);
        auto marked = std::make_shared<FineOccupancy>(*fine);
        marked->made_grid = true;
        fine = std::move(marked);
        out.thin = true;
        out.warnings.push_back("thin part (" + a.reason + "): the 64³ grid is made from the " + std::to_string(fine->n) +
                               "³ fine input (" + thin_grid_name(opt.thin.grid) + ")");
      }
    }
  }
  out.target = occupancy_from_sdf(out.target_sdf);
  if (inside_fraction(out.target_sdf) <= 0)
    return Error(ErrorKind::InvalidValue, vanishes_message(name, out.target_sdf.nx()));
  out.input_sdf = radius > 0 ? round_sdf(out.target_sdf, radius) : out.target_sdf;
  if (inside_fraction(out.input_sdf) <= 0)
    return Error(ErrorKind::InvalidValue, rounded_away_message(name, radius) + " (the part is thinner than twice the radius)");
  if (use_fine) {
    if (radius <= 0 && fine) {
      out.fine = std::move(fine);
    } else {
      auto f = fine_from_sdf(out.input_sdf, opt.fine_resolution);
      if (!f) return f.error().context(name);
      out.fine = std::make_shared<const FineOccupancy>(std::move(*f));
    }
  }
  return {};
}

// A surface evaluated as `prismcad reconstruct` reads a mesh or STEP: aligned into the part's own frame
// (AlignMode::Auto) and voxelized into the canonical frame as load_input does; the fine input from the
// surface (fine_voxelize.h, with its exact faces), the thin-part grid and the rounding as for CAD JSON.
// With a job rotation (EvalJob::rotate) `surface` and `solid` (the ground truth, source units; may be
// empty for a mesh) are first turned by it about the surface's box centre. Fills the grids, the
// ground truth, to_source (canonical -> the (turned) source) and the alignment.
Status load_aligned(const EvalJob& job, const EvalInputOptions& opt, InputKind kind, const std::string& format,
                    TriMesh surface, const ReferenceSolid& solid, EvalInput& out) {
  out.ground_truth = "mesh";
  if (!solid.empty()) {
    out.gt_solid = solid;
    out.ground_truth = "solid";
  }
  std::optional<Mat3d> turn;
  if (job.rotate) {
    turn = seeded_rotation(*job.rotate, job.input);
    const Vec3d c = mesh_bounds(surface).center();
    CanonicalTransform t;
    t.rotation = *turn;
    t.offset = c - *turn * c;
    for (Vec3d& v : surface.vertices) v = t.to_world(v);
    out.rotation = *turn;
    if (!solid.empty()) {
      auto turned = transformed(solid, t);
      if (!turned) return turned.error().context(job.input + ": turning the ground truth");
      out.gt_solid = std::move(*turned);
    }
  }
  LoadedInput li;
  li.path = job.input;
  li.kind = kind;
  li.format = format;
  li.mesh = std::move(surface);
  InputOptions io;
  io.resolution = opt.resolution;
  io.margin = opt.margin;
  io.align = AlignMode::Auto;
  io.fine_resolution = 0;  // the fine input is made below, as for CAD JSON (finish)
  io.keep_empty = opt.fine_resolution > 0;
  if (auto st = voxelize_surface(li, io); !st) {
    if (st.error().message.find("nothing inside") != std::string::npos)
      return Error(ErrorKind::InvalidValue, vanishes_message(job.input, opt.resolution));
    return st.error();
  }
  for (auto& w : li.warnings) out.warnings.push_back(std::move(w));
  out.alignment = li.alignment;
  if (turn) out.align_error_degrees = frame_error_degrees(li.alignment.rotation, *turn);
  out.target_sdf = std::move(li.sdf);
  out.to_source = input_transform(li, to_voxel_units(out.target_sdf));
  out.gt_surface = std::move(li.mesh);
  return finish(out, job.round, job.input, opt, mesh_fine_maker(out.gt_surface, out.to_source, opt));
}

Expected<EvalInput> load_other(const EvalJob& job, const EvalInputOptions& opt);

// --rotate or --align auto on a STEP file or a mesh: read the surface (and STEP's solid) without
// voxelizing it.
Expected<EvalInput> load_other_aligned(const EvalJob& job, const EvalInputOptions& opt) {
  auto fmt = detect_input_format(job.input);
  if (!fmt) return fmt.error();
  EvalInput out;
  if (fmt->kind == InputKind::VoxelGrid) {
    if (!job.rotate) return load_other(job, opt);  // --align auto: a grid keeps its frame, as in reconstruct
    return Error(ErrorKind::InvalidValue, job.input + ": --rotate needs a part with a surface (CAD JSON, STEP or a mesh); a voxel grid has none to turn");
  }
  if (fmt->kind == InputKind::Step) {
    auto m = read_step(job.input);
    if (!m) return m.error();
    out.source = "step";
    out.warnings = m->warnings;
    if (auto st = load_aligned(job, opt, InputKind::Step, fmt->name, std::move(m->mesh), m->solid, out); !st) return st.error();
    return out;
  }
  auto m = read_mesh(job.input);
  if (!m) return m.error();
  out.source = "mesh";
  if (auto st = load_aligned(job, opt, InputKind::Mesh, fmt->name, std::move(*m), ReferenceSolid{}, out); !st) return st.error();
  return out;
}

Expected<EvalInput> load_sample(const EvalJob& job, const EvalInputOptions& opt) {
  const fs::path dir(job.input);
  EvalInput out;
  out.source = "synthetic";
  auto in = read_npy_grid3((dir / "input.npy").string());
  if (!in) return in.error();
  auto tg = read_npy_grid3((dir / "target.npy").string());
  if (!tg) return tg.error();
  if (in->sdf.dims() != tg->sdf.dims())
    return Error(ErrorKind::InvalidValue, job.input + ": input.npy and target.npy differ in shape");
  if (!is_bare_canonical(in->sdf, opt.resolution))
    return Error(ErrorKind::InvalidValue, job.input + ": input.npy is not a " + std::to_string(opt.resolution) +
                                              "³ grid in voxel units (origin 0, spacing 1)");
  auto recipe = read_file_bytes((dir / "recipe.json").string());
  if (!recipe) return recipe.error();
  try {
    const auto j = nlohmann::json::parse(*recipe);
    out.gt_recipe = j.at("recipe").get<std::string>();
    out.gt_extrusions = int(j.at("extrusions").size());
    out.gt_axis_aligned = true;  // synthetic parts extrude along the grid axes only
  } catch (const nlohmann::json::exception& e) {
    return Error(ErrorKind::Format, (dir / "recipe.json").string() + ": " + e.what());
  }
  out.target_sdf = std::move(tg->sdf);
  out.target = occupancy_from_sdf(out.target_sdf);
  out.input_sdf = std::move(in->sdf);
  if (inside_fraction(out.target_sdf) <= 0 && inside_fraction(out.input_sdf) <= 0)
    return Error(ErrorKind::InvalidValue, vanishes_message(job.input, out.target_sdf.nx()));
  if (job.round_given && job.round > 0) {
    out.input_sdf = round_sdf(out.input_sdf, job.round);
    if (inside_fraction(out.input_sdf) <= 0) return Error(ErrorKind::InvalidValue, rounded_away_message(job.input, job.round));
  }
  if (opt.fine_resolution > 0) {
    auto f = fine_from_sdf(out.input_sdf, opt.fine_resolution);
    if (!f) return f.error().context(job.input);
    out.fine = std::make_shared<const FineOccupancy>(std::move(*f));
  }
  return out;
}

Expected<EvalInput> load_cad_json(const EvalJob& job, const EvalInputOptions& opt) {
  auto text = read_file_bytes(job.input);
  if (!text) return text.error();
  CadJsonFormat format;
  try {
    const auto j = nlohmann::json::parse(*text);
    if (!j.is_object()) throw std::runtime_error("the top level is not an object");
    if (j.contains("timeline"))  // Fusion files also carry a "sequence"; DeepCAD's have no timeline
      format = CadJsonFormat::Fusion360;
    else if (j.contains("sequence"))
      format = CadJsonFormat::DeepCad;
    else
      return Error(ErrorKind::Format, job.input + ": neither DeepCAD JSON (\"sequence\") nor Fusion 360 Gallery JSON (\"timeline\")");
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, job.input + ": not JSON: " + e.what());
  }
  auto seq = parse_cad_json(*text, format, job.input);
  if (!seq) return seq.error();
  auto solid = build_sequence(*seq);
  if (!solid) return solid.error();
  if (!solid->valid) return Error(ErrorKind::Geometry, job.input + ": the built solid is not valid: " + solid->failed_check);
  if (job.rotate || opt.align == AlignMode::Auto) {
    EvalInput out;
    out.source = format == CadJsonFormat::DeepCad ? "deepcad" : "fusion";
    out.gt_extrusions = solid->features_built;
    out.gt_axis_aligned = seq->axis_aligned();
    out.warnings = solid->warnings;
    auto ref = reference_solid(*solid);
    if (!ref) return ref.error().context(job.input);
    if (auto st = load_aligned(job, opt, InputKind::Mesh, out.source, solid->mesh, *ref, out); !st) return st.error();
    if (!job.rotate) {  // the result comes back in the part's own pose, where the truth's intent is
      auto truth = intent_truth(*seq, *solid);
      if (truth)
        out.intent_truth = std::move(*truth);
      else
        out.warnings.push_back(job.input + ": no design-intent score: " + truth.error().message);
    }
    return out;
  }
  ImportGridOptions gopt;
  gopt.resolution = opt.resolution;
  gopt.margin = opt.margin;
  gopt.voxelize.threads = opt.threads;
  auto grids = voxelize_sequence_solid(*solid, gopt);
  if (!grids) return grids.error().context(job.input);
  EvalInput out;
  out.source = format == CadJsonFormat::DeepCad ? "deepcad" : "fusion";
  out.gt_extrusions = solid->features_built;
  out.gt_axis_aligned = seq->axis_aligned();
  out.warnings = solid->warnings;
  out.target_sdf = std::move(grids->input_sdf);
  if (auto st = finish(out, job.round, job.input, opt, mesh_fine_maker(solid->mesh, grids->transform, opt)); !st) return st.error();
  auto ref = reference_solid(*solid);
  if (!ref) return ref.error().context(job.input);
  out.ground_truth = "solid";
  out.gt_solid = std::move(*ref);
  out.gt_surface = std::move(solid->mesh);
  out.to_source = grids->transform;
  auto truth = intent_truth(*seq, *solid);
  if (truth)
    out.intent_truth = std::move(*truth);
  else
    out.warnings.push_back(job.input + ": no design-intent score: " + truth.error().message);
  return out;
}

Expected<EvalInput> load_other(const EvalJob& job, const EvalInputOptions& opt) {
  InputOptions io;
  io.resolution = opt.resolution;
  io.margin = opt.margin;
  io.fine_resolution = 0;  // the evaluation's canonical frame is its own (below), and so is its fine input
  io.keep_empty = opt.fine_resolution > 0;
  auto in = load_input(job.input, io);
  if (!in) return in.error();
  EvalInput out;
  out.warnings = in->warnings;
  FineMaker fine;
  if (in->kind == InputKind::VoxelGrid) {
    out.source = "voxel";
    if (is_bare_canonical(in->sdf, opt.resolution)) {
      out.target_sdf = std::move(in->sdf);
    } else {
      NormalizeOptions no;
      no.resolution = opt.resolution;
      no.margin = opt.margin;
      auto c = to_canonical(in->sdf, no);
      if (!c) return c.error().context(job.input);
      out.target_sdf = std::move(c->sdf);
      if (in->sdf.nx() > opt.resolution || in->sdf.ny() > opt.resolution || in->sdf.nz() > opt.resolution) {
        const CanonicalTransform to_grid = c->transform;
        fine = [&in, to_grid, &opt]() -> Expected<std::shared_ptr<const FineOccupancy>> {
          auto f = fine_from_grid(in->sdf, to_grid, opt.fine_resolution);
          if (!f) return f.error();
          return std::make_shared<const FineOccupancy>(std::move(*f));
        };
      }
    }
  } else {
    // load_input voxelized the surface into the canonical frame in world units: the same samples in
    // voxel units are that grid with its values divided by the voxel size.
    out.source = in->kind == InputKind::Step ? "step" : "mesh";
    out.target_sdf = std::move(in->sdf);
    out.to_source = to_voxel_units(out.target_sdf);
    out.gt_surface = std::move(in->mesh);
    out.ground_truth = "mesh";
    if (in->kind == InputKind::Step && !in->solid.empty()) {
      out.ground_truth = "solid";
      out.gt_solid = in->solid;
    }
    fine = mesh_fine_maker(out.gt_surface, out.to_source, opt);
  }
  if (auto st = finish(out, job.round, job.input, opt, fine); !st) return st.error();
  return out;
}

}  // namespace

bool is_sample_dir(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::exists(fs::path(path) / "input.npy", ec);
}

Expected<std::vector<std::string>> expand_inputs(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    std::error_code ec;
    const fs::file_status st = fs::status(a, ec);
    if (ec || !fs::exists(st)) return Error(ErrorKind::Io, a + ": no such file or directory");
    if (fs::is_directory(st) && !is_sample_dir(a))
      expand_dir(fs::path(a), out);
    else
      out.push_back(a);
  }
  return out;
}

std::vector<EvalJob> make_jobs(const std::vector<std::string>& inputs, const std::vector<double>& rounds) {
  std::vector<EvalJob> jobs;
  for (const std::string& in : inputs) {
    if (rounds.empty()) {
      jobs.push_back({in, is_sample_dir(in) ? sample_radius(in) : 0.0, false, std::nullopt});
      continue;
    }
    for (double r : rounds) jobs.push_back({in, r, true, std::nullopt});
  }
  return jobs;
}

Expected<std::pair<int, int>> parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  auto bad = [&] { return Error(ErrorKind::InvalidValue, "--shard: expected i/N with 0 <= i < N, got '" + text + "'"); };
  if (slash == std::string::npos) return bad();
  try {
    size_t a = 0, b = 0;
    const std::string si = text.substr(0, slash), sn = text.substr(slash + 1);
    const int i = std::stoi(si, &a), n = std::stoi(sn, &b);
    if (a != si.size() || b != sn.size() || n < 1 || i < 0 || i >= n) return bad();
    return std::make_pair(i, n);
  } catch (const std::exception&) {
    return bad();
  }
}

std::vector<std::string> shard_inputs(const std::vector<std::string>& inputs, int index, int count) {
  std::vector<std::string> out;
  for (size_t k = 0; k < inputs.size(); ++k)
    if (count <= 1 || int(k % size_t(count)) == index) out.push_back(inputs[k]);
  return out;
}

std::string load_failure_cause(const std::string& message) {
  if (message.find(kVanishesAtVoxelization) != std::string::npos) return "voxelization";
  if (message.find(kRoundedAway) != std::string::npos) return "rounded_away";
  return "load";
}

bool cad_json_ground_truth(const std::string& path, std::optional<int>* extrusions, std::optional<bool>* axis_aligned) {
  const std::string source = input_source_guess(path);
  if (source != "deepcad" && source != "fusion") return false;
  auto text = read_file_bytes(path);
  if (!text) return false;
  try {
    auto seq = parse_cad_json(*text, source == "deepcad" ? CadJsonFormat::DeepCad : CadJsonFormat::Fusion360, path);
    if (!seq) return false;
    *extrusions = int(seq->extrudes.size());
    *axis_aligned = seq->axis_aligned();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::optional<IntentTruth> cad_json_intent_truth(const std::string& path) {
  const std::string source = input_source_guess(path);
  if (source != "deepcad" && source != "fusion") return std::nullopt;
  auto text = read_file_bytes(path);
  if (!text) return std::nullopt;
  try {
    auto seq = parse_cad_json(*text, source == "deepcad" ? CadJsonFormat::DeepCad : CadJsonFormat::Fusion360, path);
    if (!seq) return std::nullopt;
    SequenceBuildOptions bo;
    bo.tessellate = false;
    auto solid = build_sequence(*seq, bo);
    if (!solid || !solid->valid) return std::nullopt;
    auto truth = intent_truth(*seq, *solid);
    if (!truth) return std::nullopt;
    return std::move(*truth);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string input_source_guess(const std::string& path) {
  if (is_sample_dir(path)) return "synthetic";
  const std::string e = lower(fs::path(path).extension().string());
  if (e == ".json") {
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (ec || size > (64u << 20)) return "json";  // unreadable, or too large to read again for a label
    auto text = read_file_bytes(path);
    if (!text) return "json";
    try {
      const auto j = nlohmann::json::parse(*text);
      if (j.is_object() && j.contains("timeline")) return "fusion";
      if (j.is_object() && j.contains("sequence")) return "deepcad";
      return "json";
    } catch (const std::exception&) {
    }
    if (text->find("\"timeline\"") != std::string::npos) return "fusion";
    if (text->find("\"sequence\"") != std::string::npos) return "deepcad";
    return "json";
  }
  if (e == ".step" || e == ".stp") return "step";
  if (e == ".stl" || e == ".obj" || e == ".ply") return "mesh";
  if (e == ".npy" || e == ".binvox" || e == ".vti") return "voxel";
  return "file";
}

Expected<EvalInput> load_eval_input(const EvalJob& job, const EvalInputOptions& opt) {
  try {
    if (is_sample_dir(job.input)) {
      if (job.rotate)
        return Error(ErrorKind::InvalidValue, job.input + ": --rotate needs a part with a surface (CAD JSON, STEP or a mesh); a synthetic sample is a grid");
      return load_sample(job, opt);
    }
    std::error_code ec;
    if (fs::is_directory(job.input, ec))
      return Error(ErrorKind::Format, job.input + ": a directory without input.npy is not a sample");
    if (lower(fs::path(job.input).extension().string()) == ".json") return load_cad_json(job, opt);
    return job.rotate || opt.align == AlignMode::Auto ? load_other_aligned(job, opt) : load_other(job, opt);
  } catch (const std::exception& e) {  // allocation failures and the like: a failed input, not a crash
    return Error(ErrorKind::Generic, job.input + ": " + e.what());
  }
}

}  // namespace prismcad
