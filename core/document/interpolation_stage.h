#pragma once
// Profile interpolation (the paper's embedding-space figure): two loops of the chosen pair's profiles
// are embedded by the 2D profile autoencoder (core/net/profile_autoencoder.h), the embedding
// e(t) = (1 - t) e_a + t e_b is decoded back to a 128² image, and that image is retrieved against and
// fitted with the template variations like any loop (Reconstructor::fit_loop). Frames: everything is
// in the query image's pixels (pixel (a, b) covers [a, a+1] x [b, b+1], v up), the decoded shape and
// the fitted sketch alike, so they overlay directly.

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

}  // namespace prismcad
