#pragma once
// Template retrieval by embedding search (paper section 4.4): every single-loop template variation of
// the variations asset is rasterised as a 128² signed distance image (normalised pose, as the 2D
// autoencoder was trained), embedded by the autoencoder's encoder, and stored in an index. A query loop
// (profile_loops.h's query_sdf) is embedded the same way and its k nearest entries by Euclidean distance
// are the candidates the fitting starts from.
//
// Rotations: templates are drawn axis-aligned, but a loop in a part may be turned by a quarter turn
// (an L bracket lying the other way). Fitting places sketches by translation and scale only, so the
// index holds each variation in the quarter turns that differ (rotation_count()), and a candidate says
// which turn it is; the fitted template is turned the same way (compose_sketch.h) before fitting.
// Loops with several curves sets (templates with holes: annulus, plate_with_hole) are not indexed:
// holes are retrieved and fitted as loops of their own and merged into the outer loop's sketch.
//
// Index file (assets/templates/retrieval_index.bin), little-endian:
//   "PCRIDX01", uint32 header length, header JSON (format, version, dim, count, the weights' and the
//   variations' fingerprints, the entry table: template names, variation index, quarter turns), then
//   count * dim float32 embeddings. The fingerprints (FNV-1a of the file bytes) tell when the index is
//   stale: `prismcad templates index` rebuilds it.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/progress.h"
#include "core/net/profile_autoencoder.h"
#include "core/sketch/variations_io.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct RetrievalEntry {
  std::string template_name;
  int variation = 0;      ///< index of the variation within its template (SketchVariation::index)
  int quarter_turns = 0;  ///< 0..3: the variation turned by this many quarter turns (counter-clockwise)
};

struct RetrievalIndex {
  int dim = 0;
  std::vector<RetrievalEntry> entries;
  std::vector<float> embeddings;     ///< entries.size() * dim
  std::string weights_fingerprint;   ///< of the autoencoder weights file it was built with
  std::string variations_fingerprint;///< of the variations asset

  const float* embedding(size_t i) const { return embeddings.data() + i * size_t(dim); }
};

struct RetrievalHit {
  int entry = 0;          ///< index into RetrievalIndex::entries
  double distance = 0;    ///< Euclidean distance of the embeddings
};

struct IndexBuildOptions {
  int batch = 128;               ///< images per encoder call
  bool quarter_turns = true;     ///< index the distinct quarter turns of each variation
  std::vector<std::string> only_templates;  ///< non-empty: index these templates only
};

/// Quarter turns (1, 2 or 4) under which a loop looks different: 1 for a circle, 2 for a shape with a
/// half-turn symmetry, else 4 (tested on the normalised raster of the variation's defaults).
int rotation_count(const Profile& p);

/// Hex FNV-1a 64 of a file's bytes ("" and an error when it cannot be read).
Expected<std::string> file_fingerprint(const std::string& path);

/// The index of every single-loop variation. `weights_fingerprint` / `variations_fingerprint` are
/// stored as given. Error when the encoder fails.
Expected<RetrievalIndex> build_retrieval_index(const ProfileAutoencoder& ae, const VariationSet& variations,
                                               const IndexBuildOptions& opt = {}, const Progress* progress = nullptr);

Status write_retrieval_index(const std::string& path, const RetrievalIndex& index);
/// Error (Io / Format) names the file and what is wrong (bad magic, truncated, sizes).
Expected<RetrievalIndex> read_retrieval_index(const std::string& path);

/// The k nearest entries of `query` (dim floats), nearest first (ties: lower entry first).
std::vector<RetrievalHit> nearest_entries(const RetrievalIndex& index, const std::vector<float>& query, int k);

/// The variation's profile turned by `quarter_turns` quarter turns about the origin.
Profile turn_profile(const Profile& p, int quarter_turns);

}  // namespace prismcad
