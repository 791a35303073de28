#pragma once
// Adapter-internal access to the OCCT shape inside a CadSolid, for the other .cpp files of core/cad
// (export, tessellation, repair). Only forward declares OCCT's type; include <TopoDS_Shape.hxx> in the
// .cpp that uses it. Not for use outside core/cad.

class TopoDS_Shape;

namespace prismcad {

class CadSolid;

/// The solid's shape (world units). Precondition: !solid.empty().
const TopoDS_Shape& cad_shape(const CadSolid& solid);

}  // namespace prismcad
