#pragma once
// The part's own frame: three orthogonal directions that most of its surface faces, found from the
// triangles' normals, and the rotation that turns the part so those directions become the world axes.
// Scans lie at an angle and meshes exported from an assembly keep their placement, while the
// reconstruction assumes the part's faces are axis-aligned; aligning first avoids staircases.
//
// Method (principal_frame):
//  1. Every triangle contributes its unit normal n, weighted by its area. A normal and its opposite
//     are the same axis (the top and bottom of a plate), so all clustering works on axes ±n.
//  2. Dominant axis: a coarse histogram of the axes on a cube map seeds a few candidates; each is
//     refined by mean shift (the area-weighted, sign-aligned mean of the normals within
//     cluster_degrees of it, repeated until it settles). The candidate with the most area within
//     agree_degrees wins.
//  3. Second axis: among the normals within perpendicular_degrees of perpendicular to the first, the
//     dominant axis in that plane (a histogram of the doubled in-plane angle, then mean shift). The
//     third is their cross product.
//  4. Refinement: the rotation that best fits every normal within refine_degrees of ±an axis to that
//     axis (area-weighted least squares, i.e. orthogonal Procrustes), repeated until it settles. The
//     axes stay exactly orthonormal, and all three face directions inform each other.
//  5. Clean input: where at least tight_share of that area lies within tight_degrees of the axes
//     (exactly planar faces, as CAD tessellations have), the fit is repeated within tight_degrees,
//     so the facets of a fillet or chamfer that come near an axis on one side only drop out and an
//     axis-aligned part gives exactly the identity. Noisy input keeps the wider fit, which averages
//     more normals.
//  Holes, bosses and symmetric fillets add normals between the axes or pull evenly on both sides;
//  they do not move the peaks, and noise spreads the peaks without shifting them. A face within
//  refine_degrees of an axis on one side only (a shallow draft) still pulls a noisy fit, by about its
//  area share times its angle.
//
// Rules when a direction is not there:
//  - No dominant face direction (the first axis holds less than min_dominant_share of the area: a
//    sphere-like or freeform part): the inertia axes (eigenvectors of the area-weighted second moment
//    of the surface) are used instead (FrameMethod::Inertia). If the moments are isotropic (all three
//    within isotropy_tolerance) there is nothing to align: the identity (FrameMethod::Identity).
//  - An axis without a second one (a cylinder: its end caps give the axis, its side faces no single
//    direction: in the perpendicular plane, the fullest window of ±cluster_degrees stands less than
//    min_second_peak above the emptiest, relative to itself), or an inertia axis with two equal
//    moments about it: the second axis is the world axis most perpendicular to the first (the lowest
//    index on a tie), projected onto the plane perpendicular to it. The result is deterministic and
//    keeps the world axes where it can.
//
// Order and signs: the three axes are unordered and unsigned; of the 24 proper rotations that
// permute and sign them, the result is the one closest to the identity (largest trace; the first in
// a fixed enumeration order on a tie). An axis-aligned part gives exactly the identity, a part turned
// by less than 45° gives that turn undone, and the user's "up" stays up where it is a face direction.
//
// Frames and units: `rotation` maps input coordinates to the aligned frame, rotating about `centre`,
// the centre of the input's bounding box: aligned = centre + rotation * (p - centre). The aligned part
// stays where the input was. Angles are degrees; shares are fractions of the total surface area.

#include <array>
#include <string>

#include "core/common/expected.h"
#include "core/common/mat3.h"
#include "core/common/vec.h"
#include "core/mesh/tri_mesh.h"

namespace prismcad {

/// How the frame was found. Values are stable (they may be written to files): never reuse one.
enum class FrameMethod : int {
  Normals = 0,   ///< from the clustered face normals (the usual case for a prismatic part)
  Inertia = 1,   ///< no face direction dominates: the surface's inertia axes
  Identity = 2,  ///< neither normals nor inertia define axes (a sphere): the input frame is kept
};

/// "normals", "inertia", "identity".
const char* frame_method_name(FrameMethod m);

struct PrincipalFrameOptions {
  double cluster_degrees = 8.0;        ///< mean-shift window half-angle while finding an axis
  /// Normals within this of ±an axis refine it: wider is steadier under noise (more normals averaged)
  /// but lets a face near an axis on one side pull the fit (see tight_degrees for clean input).
  double refine_degrees = 12.0;
  double tight_degrees = 1.0;          ///< clean input: the window of the final refit (step 5)
  double tight_share = 0.5;            ///< step 5 runs when this share of the refined area is that tight
  double agree_degrees = 5.0;          ///< normals within this of ±an axis agree with the frame
  double perpendicular_degrees = 10.0; ///< second axis: normals within this of perpendicular to the first
  /// Below this share of the area within agree_degrees of the dominant axis, no face direction
  /// dominates and the inertia axes are used (a uniform sphere puts 1 - cos(5°) = 0.4% there).
  double min_dominant_share = 0.03;
  /// Second axis: contrast (fullest - emptiest) / fullest of the windows of ±cluster_degrees over
  /// the in-plane axes of the perpendicular normals' area. Below this the plane has no dominant
  /// direction (a 64-gon cylinder's sides give 0.2-0.3; a 32-gon's facets already count as faces) and
  /// the second axis is completed from the world axes. Noise that scatters facets everywhere raises
  /// both windows alike, so a noisy box side still stands out.
  double min_second_peak = 0.5;
  /// Inertia: two moments closer than this (relative to the largest) define no axis between them.
  double isotropy_tolerance = 0.01;
  /// A result within this angle of the identity is returned as exactly the identity (rounding in the
  /// sums of an axis-aligned part's normals, far below any real misalignment).
  double snap_degrees = 1e-6;
  int histogram_bins = 24;             ///< cube-map bins per face side for seeding the dominant axis
  int refine_iterations = 50;          ///< refinement rounds at most (it stops once settled)
};

struct PrincipalFrame {
  Mat3d rotation;                      ///< input -> aligned (proper: det +1), about `centre`
  Vec3d centre;                        ///< bounding-box centre of the input mesh (world units)
  double angle_degrees = 0;            ///< rotation angle of `rotation` from the identity
  double agreeing_share = 0;           ///< area share with normal within agree_degrees of ±an axis
  std::array<double, 3> axis_share{};  ///< the same per aligned axis (x, y, z)
  FrameMethod method = FrameMethod::Identity;
  /// Axes found from the part itself (normals or inertia) rather than completed from the world axes:
  /// 3 for a box, 1 for a cylinder, 0 for Identity.
  int found_axes = 0;
};

/// The part's frame from its surface. Errors (ErrorKind::InvalidValue): no triangles, a triangle
/// index out of range, a non-finite vertex, zero total area (every triangle degenerate), options out
/// of range. Degenerate triangles among others are skipped.
Expected<PrincipalFrame> principal_frame(const TriMesh& mesh, const PrincipalFrameOptions& opts = {});

/// A point into the aligned frame and back: centre + R (p - centre), centre + Rᵀ (q - centre).
Vec3d to_aligned(const PrincipalFrame& frame, const Vec3d& p);
Vec3d from_aligned(const PrincipalFrame& frame, const Vec3d& q);

/// The mesh rotated into the aligned frame (about frame.centre), or back from it. Triangles keep
/// their order and orientation (a proper rotation). An identity rotation returns the mesh unchanged,
/// bit for bit.
TriMesh align_mesh(const TriMesh& mesh, const PrincipalFrame& frame);
TriMesh unalign_mesh(const TriMesh& mesh, const PrincipalFrame& frame);

/// One-line summary: "method normals, 23.41° from identity, 91.2% of the area agrees".
std::string frame_summary(const PrincipalFrame& frame);

}  // namespace prismcad
