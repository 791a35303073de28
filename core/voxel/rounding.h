#pragma once
// Re-initialisation of a signed distance grid at its zero level set, and the paper's rounding
// augmentation (offset inward by r, re-initialise, offset outward by r: a morphological opening that
// rounds every convex edge with radius r and leaves flat faces and concave edges alone).
//
// Method of redistance (closest-point propagation with sub-voxel surface points):
//  1. Interface voxels: those whose sign (inside = value < 0) differs from one of their 26 neighbours.
//  2. Candidate surface points of each interface voxel:
//     - the crossing on each edge to an axis neighbour of the other sign. Linear interpolation where the
//       values are linear along the edge; at a kink (an edge or corner of the surface, where another
//       face's distance takes over: always the case after the inward offset of rounding) the zero is
//       taken on the linear piece that reaches it, from the samples before and after the edge, so
//       crossings stay exact on both faces of a sharp edge;
//     - where kinked crossings occur on two or three axes, the point combining them (the edge or corner
//       point of axis-aligned faces);
//     - the Newton projection of the voxel centre onto the zero set of the trilinear interpolant.
//     Combined and projected points are kept only if no sample within two voxels is nearer to them than
//     its own distance value (a surface point cannot be; a tolerance of about h² / 8D allows for
//     interpolated values), which rejects them where they would cut an edge or float off a curved
//     surface.
//  3. Closest-point propagation: every voxel starts with the cheapest candidate of the interface voxel
//     that an exact feature transform (feature_transform.h) finds nearest to it; within 3 voxels of
//     the interface also those of the interface voxels nearest to its 26 neighbours. One forward and
//     one backward raster sweep let a voxel take a neighbour's closest point when nearer (Danielsson-
//     style, 13 neighbours each way); then a work list relaxes to the fixed point: each voxel whose
//     closest point changed after its neighbours looked at it offers it to them again, until no voxel
//     has a neighbour with a nearer closest point.
//  4. Each closest point within 12 voxels is slid along the interpolated surface towards the foot of
//     the perpendicular (a tangent step, then Newton back onto the surface) while that reduces the
//     distance; combined points (edges, corners) are their own feet and are kept.
// Cost: linear in the number of voxels, flat indexing, the per-voxel scratch in one allocation (so
// repeated calls do not page-fault); the sub-voxel work (candidates, Newton) is done only at
// interface voxels and in the refinement. Single-threaded. 64³ rounded cube: 0.46e9 instructions
// (callgrind), about 30 ms CPU (tests/bench/bench_voxel.cpp); a curved surface costs more (sphere
// about 85 ms), as every voxel refines its closest point.
// Sign: the input's. All distances in world units (anisotropic spacing handled). Measured on 64³
// (tests/voxel/test_rounding.cpp): planar faces exact (< 0.005 voxel), a sphere of radius 17 within
// 0.08 voxel everywhere, a rounded cube within 0.2 voxel everywhere and 0.05% in volume. Sharp corners
// of a grid that was itself resampled (normalize.h) come within about half a voxel.

#include "core/voxel/grid.h"

namespace prismcad {

/// Re-initialises `sdf` to the Euclidean distance to its zero level set, keeping every sign.
/// A grid without a sign change (all inside or all outside) is returned unchanged.
Grid3f redistance(const Grid3f& sdf);

/// The paper's rounding augmentation with radius `radius_voxels` (in voxels of the grid's smallest
/// spacing): redistance(sdf + r) - r. r <= 0 returns the input unchanged. Parts thinner than 2 r vanish
/// (an opening removes them); when nothing at all is left inside after the inward offset the result is
/// sdf + r, which has no negative value.
Grid3f round_sdf(const Grid3f& sdf, double radius_voxels);

/// Volume of the inside of a signed distance grid, world units³, with a sub-voxel estimate: each voxel
/// contributes clamp(0.5 - sdf / h, 0, 1) of its volume (h = geometric mean spacing), i.e. a one-voxel
/// wide linear ramp across the surface. Exact for a planar face normal to an axis (isotropic spacing)
/// when values are true distances; compare inside_fraction (occupancy.h) for the plain voxel count.
double sdf_volume(const Grid3f& sdf);

}  // namespace prismcad
