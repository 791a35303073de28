#pragma once
// Adapter-internal access to the OCCT shape inside a CadSolid, for the other .cpp files of core/cad
// (export, tessellation, repair, solid metrics). Only forward declares OCCT's type; include <TopoDS_Shape.hxx> in the
// .cpp that uses it. Not for use outside core/cad.

class TopoDS_Shape;

namespace prismcad {

class CadSolid;
class ReferenceSolid;
struct SequenceSolid;

/// The solid's shape (world units). Precondition: !solid.empty().
const TopoDS_Shape& cad_shape(const CadSolid& solid);

/// A CadSolid holding `shape` (world units), measured and checked as build_solid checks its result
/// (no ShapeFix).
CadSolid make_cad_solid(const TopoDS_Shape& shape);

/// The shape of an imported sequence's solid (its build units). Precondition: solid.shape is set.
const TopoDS_Shape& sequence_shape(const SequenceSolid& solid);

/// A ReferenceSolid (solid_metrics.h) holding `shape`, its volume and bounds measured.
ReferenceSolid make_reference_solid(const TopoDS_Shape& shape);

}  // namespace prismcad
