// STEP reading and triangulation with OpenCASCADE. See step_read.h.

#include "core/cad/step_read.h"

#include "core/cad/occt_ops.h"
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
#include <Interface_EntityIterator.hxx>
#include <Interface_Graph.hxx>
#include <Interface_InterfaceModel.hxx>
#include <StepBasic_ProductDefinition.hxx>
#include <StepBasic_ProductDefinitionRelationship.hxx>
#include <StepData_Protocol.hxx>
#include <StepData_ReadWriteModule.hxx>
#include <StepData_UndefinedEntity.hxx>
#include <StepData_WriterLib.hxx>
#include <StepGeom_Curve.hxx>
#include <StepGeom_Pcurve.hxx>
#include <StepRepr_DefinitionalRepresentation.hxx>
#include <StepRepr_RepresentationItem.hxx>
#include <StepRepr_ProductDefinitionShape.hxx>
#include <StepRepr_Representation.hxx>
#include <StepRepr_RepresentationRelationship.hxx>
#include <StepShape_ContextDependentShapeRepresentation.hxx>
#include <StepShape_ShapeDefinitionRepresentation.hxx>
#include <StepShape_ShapeRepresentation.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TCollection_HAsciiString.hxx>
#include <Poly_Triangulation.hxx>
#include <Precision.hxx>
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

#include <algorithm>
#include <cctype>
#include <charconv>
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

/// Checks the entity references and the numbers of a STEP file's text before OCCT reads it. OCCT's
/// reader resolves a reference to an undefined entity unpredictably, and its own checks (run inside
/// ReadFile) recurse without bound through an ORIENTED_EDGE whose edge element leads back to an
/// oriented edge of the chain (a stack overflow, no exception). A number at or beyond OCCT's infinity
/// (Precision::Infinite(), 2e100) is no length of a part, and one used as a circle's radius (1e200)
/// crashed its shape healing (SIGSEGV in AppParCurves_MultiCurve::Degree). Returns a message, or ""
/// when the text is sound. One pass over the text; strings ('...') and comments are skipped.
std::string check_step_references(const std::string& text) {
  std::unordered_set<uint64_t> defined;
  std::unordered_map<uint64_t, uint64_t> oriented_edge;  // ORIENTED_EDGE id -> its edge element
  uint64_t current = 0, first_ref = 0, missing_example = 0;
  size_t huge = 0;  // numbers OCCT takes for infinite (Precision::Infinite(), 2e100) or that overflow
  std::string huge_example;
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
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {  // a keyword or an enumeration: no number in it
      size_t j = i + 1;
      while (j < n && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
      i = j - 1;
      at_start = false;
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || (c == '-' && i + 1 < n && std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      double v = 0;
      const char* first = text.data() + i;
      const auto [end, ec] = std::from_chars(first, text.data() + n, v);  // locale-independent
      if ((ec == std::errc::result_out_of_range || !(std::fabs(v) < Precision::Infinite())) && huge++ == 0)
        huge_example = std::string(first, std::min<size_t>(size_t(end - first), 40));
      if (end > first) i += size_t(end - first) - 1;
      at_start = false;
      continue;
    }
    at_start = false;
  }
  if (huge > 0)
    return "malformed STEP data: " + std::to_string(huge) + " number" + (huge == 1 ? "" : "s") +
           " beyond OpenCASCADE's infinity (2e100; the first: " + huge_example + ")";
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

/// The STEP keyword of an entity as the file writes it ("SURFACE_STYLE_RENDERING_WITH_PROPERTIES", or
/// "(LENGTH_UNIT NAMED_UNIT SI_UNIT)" for a complex entity); OCCT's class name when the protocol
/// does not know the entity.
std::string step_type_name(const Handle(Standard_Transient)& ent, StepData_WriterLib& lib) {
  if (ent.IsNull()) return "(null)";
  if (Handle(StepData_UndefinedEntity) u = Handle(StepData_UndefinedEntity)::DownCast(ent); !u.IsNull())
    return u->StepType();
  Handle(StepData_ReadWriteModule) module;
  Standard_Integer cn = 0;
  if (lib.Select(ent, module, cn) && !module.IsNull()) {
    if (!module->IsComplex(cn)) return module->StepType(cn).ToCString();
    TColStd_SequenceOfAsciiString types;
    if (module->ComplexType(cn, types)) {
      std::string s = "(";
      for (int i = 1; i <= types.Length(); ++i) s += (i > 1 ? " " : "") + std::string(types(i).ToCString());
      return s + ")";
    }
  }
  return ent->DynamicType()->Name();
}

/// Entities the translator may read: the product structure and every shape representation, and all
/// they refer to. STEPControl_Reader starts at each PRODUCT_DEFINITION and walks up (through the
/// entities that refer to it) to PRODUCT_DEFINITION_SHAPE, SHAPE_DEFINITION_REPRESENTATION,
/// NEXT_ASSEMBLY_USAGE_OCCURRENCE, CONTEXT_DEPENDENT_SHAPE_REPRESENTATION and the representation
/// relationships of a shape representation, then down into the representations' items. So every
/// entity of those kinds in the file is a start, and the set is closed under "refers to" (the
/// graph's Shareds). Styling (STYLED_ITEM and what it refers to, presentation representations,
/// layers) and property definitions refer to the geometry; the geometry never refers to them.
bool is_shape_structure(const Handle(Standard_Transient)& ent) {
  if (ent->IsKind(STANDARD_TYPE(StepBasic_ProductDefinition))) return true;
  if (ent->IsKind(STANDARD_TYPE(StepBasic_ProductDefinitionRelationship))) return true;  // NAUO and kin
  if (ent->IsKind(STANDARD_TYPE(StepRepr_ProductDefinitionShape))) return true;
  if (ent->IsKind(STANDARD_TYPE(StepShape_ShapeDefinitionRepresentation))) return true;
  if (ent->IsKind(STANDARD_TYPE(StepShape_ContextDependentShapeRepresentation))) return true;
  if (ent->IsKind(STANDARD_TYPE(StepShape_ShapeRepresentation))) return true;
  if (ent->IsKind(STANDARD_TYPE(StepRepr_RepresentationRelationship))) {
    // A relationship between shape representations (SRR, with a transformation: an assembly
    // placement); one that failed to load counts too. Relationships of presentation
    // representations alone do not.
    Handle(StepRepr_RepresentationRelationship) rr = Handle(StepRepr_RepresentationRelationship)::DownCast(ent);
    if (rr->Rep1().IsNull() || rr->Rep2().IsNull()) return true;
    return rr->Rep1()->IsKind(STANDARD_TYPE(StepShape_ShapeRepresentation)) ||
           rr->Rep2()->IsKind(STANDARD_TYPE(StepShape_ShapeRepresentation));
  }
  return false;
}

struct FailedEntities {
  std::vector<std::string> file;           ///< fails of the file as a whole ("Unresolved Reference ...")
  std::vector<std::string> fatal;          ///< "entity #62 VECTOR: Parameter ...": the translator may reach it
  std::vector<StepSkippedEntity> skipped;  ///< failed, but outside what the translator reads
  bool sorted = true;                      ///< false: a fail of the file left every failed entity in `fatal`
};

/// Sorts the entities whose load failed (ModelCheckList's fails) into those the translator may reach
/// (fatal) and the others (skipped). A fail attached to no entity (an unresolved reference) is a fail
/// of the file, fatal too.
FailedEntities classify_failed_entities(STEPControl_Reader& reader) {
  FailedEntities out;
  const Handle(XSControl_WorkSession)& ws = reader.WS();
  Interface_CheckIterator checks = ws->ModelCheckList(Standard_True);
  const Handle(Interface_InterfaceModel) model = ws->Model();
  struct Failed {
    Handle(Standard_Transient) ent;
    Standard_Integer number;
    std::string message;
  };
  std::vector<Failed> failed;
  for (checks.Start(); checks.More(); checks.Next()) {
    const Handle(Interface_Check)& c = checks.Value();
    if (c.IsNull() || !c->HasFailed()) continue;
    const std::string message = c->NbFails() > 0 ? c->CFail(1) : "failed to load";
    const Handle(Standard_Transient)& ent = c->Entity();
    const Standard_Integer number = (!ent.IsNull() && !model.IsNull()) ? model->Number(ent) : 0;
    if (number <= 0) {
      out.file.push_back(message);
      continue;
    }
    failed.push_back({ent, number, message});
  }
  if (failed.empty()) return out;
  StepData_WriterLib lib(Handle(StepData_Protocol)::DownCast(ws->Protocol()));
  auto describe = [&](const Failed& f) {
    const Handle(TCollection_HAsciiString) l = model->StringLabel(f.ent);
    const std::string label = l.IsNull() ? "#" + std::to_string(f.number) : std::string(l->ToCString());
    return StepSkippedEntity{label, step_type_name(f.ent, lib), f.message};
  };
  auto fatal = [](const StepSkippedEntity& d) { return "entity " + d.label + " " + d.type + ": " + d.reason; };
  if (!out.file.empty()) {  // the graph itself is in doubt: refuse without sorting
    out.sorted = false;
    for (const Failed& f : failed) out.fatal.push_back(fatal(describe(f)));
    return out;
  }

  const Interface_Graph& graph = ws->Graph();
  const Standard_Integer n = model->NbEntities();
  std::vector<char> reached(size_t(n) + 1, 0);
  std::vector<Standard_Integer> stack;
  for (Standard_Integer i = 1; i <= n; ++i) {
    const Handle(Standard_Transient)& ent = model->Value(i);
    if (!ent.IsNull() && is_shape_structure(ent)) {
      reached[size_t(i)] = 1;
      stack.push_back(i);
    }
  }
  while (!stack.empty()) {
    const Standard_Integer i = stack.back();
    stack.pop_back();
    for (Interface_EntityIterator it = graph.Shareds(model->Value(i)); it.More(); it.Next()) {
      const Standard_Integer j = model->Number(it.Value());
      if (j > 0 && j <= n && !reached[size_t(j)]) {
        reached[size_t(j)] = 1;
        stack.push_back(j);
      }
    }
  }

  for (const Failed& f : failed) {
    StepSkippedEntity d = describe(f);
    if (reached[size_t(f.number)])
      out.fatal.push_back(fatal(d));
    else
      out.skipped.push_back(std::move(d));
  }
  return out;
}

/// One line for the warnings: how many entities were skipped, grouped by type and reason, a few ids
/// of each group. "skipped 2 entities that no solid uses (they failed to load):
/// SURFACE_STYLE_RENDERING_WITH_PROPERTIES #218, #225 (Parameter #1 (...) is not enumeration)".
std::string skipped_summary(const std::vector<StepSkippedEntity>& skipped) {
  struct Group {
    std::string type, reason;
    std::vector<std::string> labels;
  };
  std::vector<Group> groups;
  for (const StepSkippedEntity& s : skipped) {
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const Group& x) { return x.type == s.type && x.reason == s.reason; });
    if (g == groups.end()) {
      groups.push_back({s.type, s.reason, {}});
      g = groups.end() - 1;
    }
    g->labels.push_back(s.label);
  }
  const size_t n = skipped.size();
  std::string m = "skipped " + std::to_string(n) + " entit" + (n == 1 ? "y" : "ies") +
                  " that no solid uses (" + (n == 1 ? "it" : "they") + " failed to load): ";
  const size_t kGroups = 4, kLabels = 3;
  for (size_t i = 0; i < groups.size() && i < kGroups; ++i) {
    const Group& g = groups[i];
    if (i > 0) m += "; ";
    m += g.type + " ";
    for (size_t k = 0; k < g.labels.size() && k < kLabels; ++k) m += (k > 0 ? ", " : "") + g.labels[k];
    if (g.labels.size() > kLabels) m += " and " + std::to_string(g.labels.size() - kLabels) + " more";
    m += " (" + g.reason + ")";
  }
  if (groups.size() > kGroups) m += "; " + std::to_string(groups.size() - kGroups) + " more kinds";
  return m;
}

/// The 2D curve of every PCURVE: OCCT's translator takes the first item of its
/// DEFINITIONAL_REPRESENTATION as a curve without checking (StepToTopoDS_TranslateEdge::MakePCurve: a
/// SIGSEGV when the item is, say, an ORIENTED_EDGE, which loads without a fail since any
/// representation item is legal there). Returns a message, or "" when every PCURVE holds a curve.
std::string check_pcurves(const Handle(Interface_InterfaceModel)& model, StepData_WriterLib& lib) {
  for (Standard_Integer i = 1; i <= model->NbEntities(); ++i) {
    Handle(StepGeom_Pcurve) pc = Handle(StepGeom_Pcurve)::DownCast(model->Value(i));
    if (pc.IsNull()) continue;
    const Handle(StepRepr_DefinitionalRepresentation) dr = pc->ReferenceToCurve();
    auto label = [&](const Handle(Standard_Transient)& e) {
      const Handle(TCollection_HAsciiString) l = model->StringLabel(e);
      return l.IsNull() ? std::string("#?") : std::string(l->ToCString());
    };
    std::string problem;
    if (dr.IsNull())
      problem = "no DEFINITIONAL_REPRESENTATION";
    else if (dr->Items().IsNull() || dr->NbItems() < 1)
      problem = "an empty DEFINITIONAL_REPRESENTATION";
    else if (const Handle(StepRepr_RepresentationItem) item = dr->ItemsValue(1);
             item.IsNull() || !item->IsKind(STANDARD_TYPE(StepGeom_Curve)))
      problem = "in its DEFINITIONAL_REPRESENTATION " + label(dr) + " " +
                (item.IsNull() ? std::string("nothing") : step_type_name(item, lib) + " " + label(item)) +
                " where a 2D curve belongs";
    if (problem.empty()) continue;
    return "PCURVE " + label(pc) + " has " + problem;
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
  // An entity that failed to load (a reference to an entity of the wrong type, an unset enumeration)
  // keeps null fields, which OCCT's translator dereferences (a SIGSEGV, no exception) when it reaches
  // the entity. Refuse the file when the shape's geometry or structure uses one; skip the others.
  const FailedEntities failed = classify_failed_entities(reader);
  if (!failed.file.empty() || !failed.fatal.empty()) {
    std::string m = "malformed STEP data: ";
    if (!failed.file.empty()) m += failed.file.front() + (failed.fatal.empty() ? "" : "; ");
    if (const size_t n = failed.fatal.size(); n > 0)
      m += std::to_string(n) + " entit" + (n == 1 ? "y" : "ies") + " failed to load (" + failed.fatal.front() + ")" +
           (failed.sorted ? std::string(", and the shape uses ") + (n == 1 ? "it" : "them") : std::string());
    if (!failed.skipped.empty())
      m += " (and " + std::to_string(failed.skipped.size()) + " that no solid uses)";
    return err(ErrorKind::Format, m);
  }
  {
    StepData_WriterLib lib(Handle(StepData_Protocol)::DownCast(reader.WS()->Protocol()));
    const std::string bad_pcurve = check_pcurves(reader.WS()->Model(), lib);
    if (!bad_pcurve.empty()) return err(ErrorKind::Format, "malformed STEP data: " + bad_pcurve);
  }
  const int roots = reader.NbRootsForTransfer();
  if (roots <= 0) return err(ErrorKind::Format, "the STEP file has no transferable roots (no shape)");
  const int transferred = reader.TransferRoots();
  if (transferred <= 0) return err(ErrorKind::Geometry, "none of the " + std::to_string(roots) + " STEP roots could be transferred to a shape");
  const TopoDS_Shape shape = reader.OneShape();
  if (shape.IsNull()) return err(ErrorKind::Geometry, "the STEP transfer produced an empty shape");

  StepModel model;
  model.skipped = failed.skipped;
  if (!model.skipped.empty()) model.warnings.push_back(skipped_summary(model.skipped));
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
    return Error(ErrorKind::Geometry, path + ": OpenCASCADE error: " + occt_failure_text(e));
  } catch (const std::exception& e) {
    return Error(ErrorKind::Generic, path + ": error while reading STEP: " + e.what());
  } catch (...) {
    return Error(ErrorKind::Generic, path + ": unknown error while reading STEP");
  }
}

}  // namespace prismcad
