// prismcad eval --gallery: see eval_gallery.h.
#include "app/eval_gallery.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/cad/cad_export.h"
#include "core/common/atomic_file.h"
#include "core/eval/eval_inputs.h"
#include "core/mesh/marching_cubes.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/mesh_renderer.h"
#include "render/side_by_side.h"

namespace fs = std::filesystem;

namespace prismcad::app {
namespace {

std::string num(const std::optional<double>& v, const char* f = "%.3f", double scale = 1.0) {
  if (!v) return "–";
  char buf[48];
  std::snprintf(buf, sizeof buf, f, *v * scale);
  return buf;
}

std::string radius_text(double r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::round(r * 1e6) / 1e6 + 0.0);
  return buf;
}

// A file name from an input path and radius: the path's last component, characters other than
// letters, digits, '-', '_' and '.' replaced.
std::string image_name(int rank, const char* kind, const EvalRecord& r) {
  std::string stem = fs::path(r.input).filename().string();
  if (stem.empty()) stem = "input";
  for (char& c : stem)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s_%02d_", kind, rank);
  return buf + stem + "_r" + radius_text(r.round) + ".png";
}

// Table cells may not hold '|' or newlines.
std::string cell(std::string s) {
  for (char& c : s)
    if (c == '|' || c == '\n' || c == '\r') c = ' ';
  if (s.size() > 240) s = s.substr(0, 237) + "...";
  return s.empty() ? "–" : s;
}

EvalJob job_of(const EvalRecord& r) {
  EvalJob j;
  j.input = r.input;
  j.round = r.round;
  j.round_given = !is_sample_dir(r.input);  // a synthetic sample is evaluated as it is unless --round said otherwise
  return j;
}

render::DrawStyle style(float r, float g, float b) {
  render::DrawStyle s;
  s.color = {r, g, b, 1.0f};
  return s;
}

}  // namespace

Expected<GalleryReport> write_eval_gallery(const std::vector<EvalRecord>& records, const Reconstructor& reconstructor,
                                           const EvalJobOptions& opt, const GalleryOptions& gallery) {
  std::error_code ec;
  fs::create_directories(gallery.dir, ec);
  if (ec) return Error(ErrorKind::Io, gallery.dir + ": cannot create the gallery folder: " + ec.message());

  // The worst valid results, then every line without a valid solid.
  std::vector<const EvalRecord*> valid, failed;
  for (const EvalRecord& r : records) (r.valid ? valid : failed).push_back(&r);
  auto score = [](const EvalRecord* r) { return r->exact_iou ? *r->exact_iou : r->cad_iou.value_or(0.0); };
  std::stable_sort(valid.begin(), valid.end(), [&](const EvalRecord* a, const EvalRecord* b) {
    if (score(a) != score(b)) return score(a) < score(b);
    if (bool(a->exact_iou) != bool(b->exact_iou)) return bool(a->exact_iou);
    return record_key(*a) < record_key(*b);
  });
  std::stable_sort(failed.begin(), failed.end(), [](const EvalRecord* a, const EvalRecord* b) {
    const std::string ca = failure_cause(*a), cb = failure_cause(*b);
    if (ca != cb) return ca < cb;
    return record_key(*a) < record_key(*b);
  });
  const size_t n = size_t(std::max(0, gallery.n));
  if (valid.size() > n) valid.resize(n);

  std::string backend = gallery.backend;
  if (backend.empty())
    for (const auto& b : render::compiled_backends())
      if (b != "glfw") {
        backend = b;
        break;
      }
  if (backend.empty()) return Error(ErrorKind::Unsupported, "gallery: no headless GL backend is built into this binary");
  render::ContextOptions co;
  co.width = 64;
  co.height = 64;
  auto ctx = render::create_context(backend, co);
  if (!ctx) return ctx.error().context("gallery");
  GalleryReport report;
  std::string valid_rows, failed_rows;
  {
    render::MeshRenderer renderer;
    if (auto st = renderer.init(); !st) return st.error().context("gallery");
    render::SideBySideOptions so;
    so.panel = gallery.image_size;
    const render::DrawStyle target_style = style(0.62f, 0.72f, 0.84f), result_style = style(0.93f, 0.62f, 0.30f),
                            input_style = style(0.55f, 0.80f, 0.55f);

    auto draw = [&](const std::string& file, const std::vector<render::SidePanel>& panels) -> std::string {
      auto img = render::render_side_by_side(renderer, panels, so);
      if (!img) {
        report.notes.push_back(file + ": " + img.error().message);
        return "(no image: " + img.error().message + ")";
      }
      if (auto st = render::write_png((fs::path(gallery.dir) / file).string(), *img); !st) {
        report.notes.push_back(st.error().message);
        return "(no image: " + st.error().message + ")";
      }
      ++report.images;
      return "![" + file + "](" + file + ")";
    };

    int rank = 0;
    for (const EvalRecord* r : valid) {
      ++rank;
      std::string picture = "–", note;
      auto in = load_eval_input(job_of(*r), opt.input);
      if (!in) {
        picture = "(input no longer loads: " + cell(in.error().message) + ")";
      } else {
        auto target = marching_cubes(in->target_sdf);
        auto res = reconstructor.run(in->input_sdf, CanonicalTransform{}, opt.reconstruct, nullptr, in->fine);
        Expected<TriMesh> result_mesh = Error(ErrorKind::Generic, "no valid solid on the re-run");
        if (res && res->valid && !res->solid.empty()) {
          result_mesh = tessellate(res->solid);
          EvalRecord again;
          score_reconstruction(*res, *in, opt, again);
          if (again.exact_iou != r->exact_iou && !(again.exact_iou && r->exact_iou && std::fabs(*again.exact_iou - *r->exact_iou) < 1e-6)) {
            note = " (re-run: exact IoU " + num(again.exact_iou) + ")";
            report.notes.push_back(r->input + " round " + radius_text(r->round) + ": the re-run gives exact IoU " +
                                   num(again.exact_iou) + ", the line " + num(r->exact_iou));
          }
        } else if (!res) {
          result_mesh = res.error();
        }
        if (!result_mesh) note += " (re-run: " + cell(result_mesh.error().message) + ")";
        const std::string file = image_name(rank, "worst", *r);
        picture = draw(file, {{target ? &*target : nullptr, target_style}, {result_mesh ? &*result_mesh : nullptr, result_style}});
      }
      valid_rows += "| " + std::to_string(rank) + " | " + cell(r->input) + " | " + radius_text(r->round) + " | " + num(r->exact_iou) +
                    note + " | " + num(r->cad_iou) + " | " + num(r->cd, "%.3f", 1000.0) + " | " + cell(r->recipe) + " | " +
                    cell(r->exact_error) + " | " + picture + " |\n";
      ++report.listed;
    }
    int drawn = 0;
    rank = 0;
    for (const EvalRecord* r : failed) {
      ++rank;
      std::string picture = "–";
      const std::string cause = failure_cause(*r);
      if (drawn < int(n) && r->stage != "input") {
        auto in = load_eval_input(job_of(*r), opt.input);
        if (in) {
          auto target = marching_cubes(in->target_sdf);
          auto input = marching_cubes(in->input_sdf);
          picture = draw(image_name(rank, "failed", *r), {{target ? &*target : nullptr, target_style},
                                                           {input ? &*input : nullptr, input_style}});
          ++drawn;
        }
      }
      failed_rows += "| " + std::to_string(rank) + " | " + cell(r->input) + " | " + radius_text(r->round) + " | " + cell(cause) +
                     " | " + cell(r->error) + " | " + picture + " |\n";
      ++report.listed;
    }
  }

  std::string md = "# Evaluation gallery\n\n";
  md += std::to_string(records.size()) + " lines. Left: the target (marching cubes of the unrounded 64³ target, blue); right: the " +
        "result's tessellation (orange), same camera, canonical frame. Rendered with the " + backend + " backend.\n\n";
  md += "## The " + std::to_string(valid.size()) + " worst valid results (by exact IoU, else voxel CAD IoU)\n\n";
  md += "| # | input | radius | exact IoU | voxel CAD IoU | CD x10³ | recipe | exact IoU error | target / result |\n";
  md += "|---:|---|---:|---:|---:|---:|---|---|---|\n" + valid_rows;
  md += "\n## Lines without a valid solid (" + std::to_string(failed.size()) + "), by cause\n\n";
  md += "The first " + std::to_string(n) + " that loaded are drawn: the target (blue) and the input after rounding (green).\n\n";
  md += "| # | input | radius | cause | error | target / input |\n|---:|---|---:|---|---|---|\n" + failed_rows;
  if (!report.notes.empty()) {
    md += "\n## Notes\n\n";
    for (const std::string& s : report.notes) md += "- " + cell(s) + "\n";
  }
  if (Status st = write_file_atomic((fs::path(gallery.dir) / "index.md").string(), md); !st) return st.error();
  return report;
}

}  // namespace prismcad::app
