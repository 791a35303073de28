#pragma once
// Profile interpolation (the paper's embedding-space figure): two loops of the chosen pair's profiles
// are embedded by the 2D profile autoencoder (core/net/profile_autoencoder.h), the embedding
// e(t) = (1 - t) e_a + t e_b is decoded back to a 128² image, and that image is retrieved against and
// fitted with the template variations like any loop (Reconstructor::fit_loop). Frames: everything is
// in the query image's pixels (pixel (a, b) covers [a, a+1] x [b, b+1], v up), the decoded shape and
// the fitted sketch alike, so they overlay directly.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/document/head_stage.h"
#include "core/infer/reconstruct.h"
#include "core/net/profile_autoencoder.h"

namespace prismcad {

/// A loop of a ProfileStage in the flat order the interpolation names them: extrusion by extrusion,
/// each extrusion's loops in extraction order.
struct LoopRef {
  int extrusion = 0;
  int loop = 0;
};
std::vector<LoopRef> profile_loop_refs(const ProfileStage& ps);

struct Interpolation {
  int a = 0, b = 0;           ///< indices into profile_loop_refs()
  double t = 0.5;
  Grid2f decoded;             ///< 128², logits of outside (inside where < 0)
  Grid2u8 mask;               ///< decoded < 0
  bool has_sketch = false;    ///< a candidate was retrieved and fitted
  LoopCandidate best;         ///< the best candidate; its sketch is placed in query pixels
};

/// Interpolates loops `a` and `b` of `ps` at `t` in [0, 1]. Errors (InvalidValue): indices or t out of
/// range; the networks' own errors.
Expected<std::shared_ptr<const Interpolation>> compute_interpolation(const ProfileAutoencoder& ae,
                                                                     const Reconstructor& rec,
                                                                     const ProfileStage& ps, int a, int b,
                                                                     double t, const ReconstructOptions& opt = {});

/// An RGBA picture of an interpolation frame, top row first.
struct InterpolationPicture {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

/// The frame as the interpolation panel shows it: the decoded shape in light blue on white, the fitted
/// sketch's curves in black over it, `scale` pixels per query pixel (v up).
InterpolationPicture draw_interpolation(const Interpolation& in, int scale = 2);

/// PNG bytes of `pic`. Error (Generic) when the encoder fails.
Expected<std::string> encode_png(const InterpolationPicture& pic);

/// The name of frame `i` of an export: "interpolation_007.png".
std::string interpolation_frame_name(int i);

/// Interpolates loops `a` and `b` of `ps` at t = i / (frames - 1) for i = 0 .. frames - 1 and writes
/// each frame's picture (draw_interpolation) as `dir`/interpolation_frame_name(i), creating `dir`;
/// every file is written atomically (a temporary beside it, renamed). Errors: frames < 2, a directory
/// that cannot be made or written (naming it), the interpolation's own errors, Cancelled through
/// `progress`.
Status export_interpolation_frames(const ProfileAutoencoder& ae, const Reconstructor& rec, const ProfileStage& ps,
                                   int a, int b, int frames, const std::string& dir, const ReconstructOptions& opt = {},
                                   const Progress* progress = nullptr);

}  // namespace prismcad
