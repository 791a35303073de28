// STEP reading and triangulation with OpenCASCADE. See step_read.h.

#include "core/cad/step_read.h"

#include "core/cad/occt_mesh.h"
#include "core/cad/occt_shape.h"

#include <BRepBndLib.hxx>
#include <BRepGProp.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Check.hxx>
#include <Interface_CheckIterator.hxx>
#include <Interface_InterfaceModel.hxx>
#include <TCollection_HAsciiString.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TopAbs_Orientation.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Solid.hxx>
#include <XSControl_WorkSession.hxx>

#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace prismcad {

namespace {

const char* status_name(IFSelect_ReturnStatus s) {
  switch (s) {
    case IFSelect_RetVoid: return "nothing read (empty or not STEP)";
    case IFSelect_RetDone: return "done";
    case IFSelect_RetError: return "error in the data";
    case IFSelect_RetFail: return "read failed";
    case IFSelect_RetStop: return "read stopped";
  }
  return "unknown status";
}

int count(const TopoDS_Shape& s, TopAbs_ShapeEnum what) {
  int n = 0;
  for (TopExp_Explorer e(s, what); e.More(); e.Next()) ++n;
  return n;
}

/// Checks the entity references of a STEP file's text before OCCT reads it. OCCT's reader resolves a
/// reference to an undefined entity unpredictably, and its own checks (run inside ReadFile) recurse
/// without bound through an ORIENTED_EDGE whose edge element leads back to an oriented edge of the
/// chain (a stack overflow, no exception). Returns a message, or "" when the references are sound.
/// One pass over the text; strings ('...') and comments are skipped.
std::string check_step_references(const std::string& text) {
  std::unordered_set<uint64_t> defined;
  std::unordered_map<uint64_t, uint64_t> oriented_edge;  // ORIENTED_EDGE id -> its edge element
  uint64_t current = 0, first_ref = 0, missing_example = 0;
  bool at_start = true, want_keyword = false, is_oriented_edge = false;
  std::vector<uint64_t> refs;
  const size_t n = text.size();
  for (size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\'') {  // a string; '' inside is an escaped quote, which the loop handles as two strings
      const size_t close = text.find('\'', i + 1);
      if (close == std::string::npos) break;
      i = close;
      at_start = want_keyword = false;
      continue;
    }
    if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      const size_t close = text.find("*/", i + 2);
      if (close == std::string::npos) break;
      i = close + 1;
      continue;
    }
    if (c == '#' && i + 1 < n && std::isdigit(static_cast<unsigned char>(text[i + 1]))) {
      uint64_t id = 0;
      size_t j = i + 1;
      for (; j < n && std::isdigit(static_cast<unsigned char>(text[j])) && id < (uint64_t(1) << 60); ++j)
        id = id * 10 + uint64_t(text[j] - '0');
      i = j - 1;
      if (at_start) {
        defined.insert(id);
        current = id;
        want_keyword = true;
        is_oriented_edge = false;
        first_ref = 0;
      } else {
        refs.push_back(id);
        if (first_ref == 0) first_ref = id;
      }
      at_start = false;
      continue;
    }
    if (c == ';') {
      if (is_oriented_edge && first_ref != 0) oriented_edge[current] = first_ref;
      at_start = true;
      want_keyword = is_oriented_edge = false;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c)) || c == '=') continue;
    if (want_keyword && std::isalpha(static_cast<unsigned char>(c))) {
      is_oriented_edge = text.compare(i, 14, "ORIENTED_EDGE(") == 0 || text.compare(i, 14, "ORIENTED_EDGE ") == 0;
      want_keyword = false;
    }
    at_start = false;
  }
  size_t missing = 0;
  for (uint64_t r : refs)
    if (!defined.count(r) && missing++ == 0) missing_example = r;
  if (missing > 0)
    return "malformed STEP data: " + std::to_string(missing) + " reference" + (missing == 1 ? "" : "s") +
           " to undefined entities (the first to #" + std::to_string(missing_example) + ")";
  // Valid files point an oriented edge at an EDGE_CURVE; follow chains of oriented edges 16 deep at most.
  for (const auto& [id, target] : oriented_edge) {
    uint64_t e = target;
    int depth = 0;
    for (auto it = oriented_edge.find(e); it != oriented_edge.end() && depth <= 16; it = oriented_edge.find(e), ++depth)
      e = it->second;
    if (depth > 16)
      return "malformed STEP data: ORIENTED_EDGE #" + std::to_string(id) + " refers back to itself through its edge elements";
  }
  return "";
}

Expected<StepModel> read_step_impl(const std::string& path, const StepReadOptions& opts) {
  auto err = [&](ErrorKind k, const std::string& m) { return Error(k, path + ": " + m); };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return err(ErrorKind::Io, "cannot open: no such file");
  if (std::filesystem::is_directory(path, ec)) return err(ErrorKind::Io, "is a directory, not a file");
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return err(ErrorKind::Io, "cannot open for reading");
    char head[16] = {0};
    in.read(head, sizeof(head));
    const std::string h(head, size_t(in.gcount()));
    if (h.empty()) return err(ErrorKind::Format, "empty file (0 bytes), not a STEP file");
    if (h.find("ISO-10303-21") == std::string::npos)
      return err(ErrorKind::Format, "not a STEP file (it does not begin with ISO-10303-21)");
    in.clear();
    in.seekg(0);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string bad_refs = check_step_references(text);
    if (!bad_refs.empty()) return err(ErrorKind::Format, bad_refs);
  }

  STEPControl_Reader reader;
  const IFSelect_ReturnStatus st = reader.ReadFile(path.c_str());
  if (st != IFSelect_RetDone) return err(ErrorKind::Format, std::string("STEP reader: ") + status_name(st));
  // An entity that failed to load (a reference to an entity of the wrong type, a missing parameter)
  // is left as a null handle that OCCT's translator dereferences (a SIGSEGV, no exception): refuse the
  // file before the transfer.
  {
    Interface_CheckIterator checks = reader.WS()->ModelCheckList(Standard_True);
    int fails = 0;
    std::string first;
    for (checks.Start(); checks.More(); checks.Next()) {
      const Handle(Interface_Check)& c = checks.Value();
      if (c.IsNull() || !c->HasFailed()) continue;
      if (fails++ == 0) {
        Handle(Interface_InterfaceModel) m = reader.WS()->Model();
        const Handle(Standard_Transient)& ent = c->Entity();
        std::string label = "entity " + std::to_string(checks.Number());
        if (!m.IsNull() && !ent.IsNull()) {
          Handle(TCollection_HAsciiString) l = m->StringLabel(ent);
          if (!l.IsNull()) label = "entity " + std::string(l->ToCString());
        }
        first = label + ": " + (c->NbFails() > 0 ? c->CFail(1) : "failed to load");
      }
    }
    if (fails > 0)
      return err(ErrorKind::Format, "malformed STEP data: " + std::to_string(fails) + " entit" +
                                        (fails == 1 ? "y" : "ies") + " failed to load (" + first + ")");
  }
  const int roots = reader.NbRootsForTransfer();
  if (roots <= 0) return err(ErrorKind::Format, "the STEP file has no transferable roots (no shape)");
  const int transferred = reader.TransferRoots();
  if (transferred <= 0) return err(ErrorKind::Geometry, "none of the " + std::to_string(roots) + " STEP roots could be transferred to a shape");
  const TopoDS_Shape shape = reader.OneShape();
  if (shape.IsNull()) return err(ErrorKind::Geometry, "the STEP transfer produced an empty shape");

  StepModel model;
  BRep_Builder builder;
  TopoDS_Compound solids;
  builder.MakeCompound(solids);
  for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) {
    builder.Add(solids, e.Current());
    ++model.solid_count;
  }
  if (model.solid_count == 0)
    return err(ErrorKind::Geometry, "contains no solid (" + std::to_string(count(shape, TopAbs_SHELL)) + " shells, " +
                                        std::to_string(count(shape, TopAbs_FACE)) + " faces): a closed solid is needed");

  Bnd_Box box;
  BRepBndLib::AddOptimal(solids, box, /*useTriangulation=*/false, /*useShapeTolerance=*/false);
  if (box.IsVoid()) return err(ErrorKind::Geometry, "the solids have an empty bounding box");
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  model.bounds.add({x0, y0, z0});
  model.bounds.add({x1, y1, z1});
  const double diag = norm(model.bounds.size());
  if (!(diag > 0) || !std::isfinite(diag)) return err(ErrorKind::Geometry, "the solids have zero or non-finite size");

  GProp_GProps vprops, sprops;
  BRepGProp::VolumeProperties(solids, vprops);
  BRepGProp::SurfaceProperties(solids, sprops);
  model.volume = vprops.Mass();
  model.area = sprops.Mass();
  model.solid = make_reference_solid(solids);

  auto meshed = mesh_shape(solids, std::max(1e-9, opts.relative_deflection) * diag, opts.angular_deflection,
                           opts.parallel, opts.relative_weld_tolerance * diag);
  if (!meshed) return err(ErrorKind::Geometry, meshed.error().message);
  model.mesh = std::move(meshed->mesh);
  model.face_count = meshed->faces;
  if (meshed->untriangulated > 0)
    model.warnings.push_back(std::to_string(meshed->untriangulated) + " of " + std::to_string(model.face_count) +
                             " faces have no triangulation");
  model.edges = edge_report(model.mesh);
  if (!model.edges.closed()) model.warnings.push_back("triangulated mesh is not closed: " + model.edges.summary());
  return model;
}

}  // namespace

Expected<StepModel> read_step(const std::string& path, const StepReadOptions& opts) {
  try {
    return read_step_impl(path, opts);
  } catch (const Standard_Failure& e) {
    const char* m = e.GetMessageString();
    return Error(ErrorKind::Geometry, path + ": OpenCASCADE error: " + e.DynamicType()->Name() +
                                          (m && *m ? std::string(": ") + m : std::string()));
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, path + ": error while reading STEP: " + e.what());
  } catch (...) {
    return Error(ErrorKind::Generic, path + ": unknown error while reading STEP");
  }
}

}  // namespace prismcad
