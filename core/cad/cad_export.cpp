// STEP and STL export of a CadSolid. See cad_export.h.

#include "core/cad/cad_export.h"

#include "core/cad/occt_ops.h"
#include "core/cad/occt_mesh.h"

#include <BRepBuilderAPI_Copy.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <Message_SequenceOfPrinters.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <mutex>
#include <utility>
#include <vector>

#include "core/cad/occt_shape.h"
#include "core/common/atomic_file.h"
#include "core/mesh/mesh_io.h"

namespace prismcad {

namespace {

std::string occt_message(const Standard_Failure& e) { return "OpenCASCADE " + occt_failure_text(e); }

const char* status_name(IFSelect_ReturnStatus s) {
  switch (s) {
    case IFSelect_RetVoid: return "nothing done";
    case IFSelect_RetDone: return "done";
    case IFSelect_RetError: return "error";
    case IFSelect_RetFail: return "failed";
    case IFSelect_RetStop: return "stopped";
  }
  return "unknown status";
}

// OCCT's STEP parameters are process-wide: one writer at a time.
std::mutex& step_mutex() {
  static std::mutex m;
  return m;
}

// Raises the trace level of OCCT's default message printers for its lifetime (the STEP writer prints
// transfer statistics to stdout otherwise). Used under step_mutex().
class QuietMessages {
 public:
  explicit QuietMessages(bool on) {
    if (!on) return;
    for (Message_SequenceOfPrinters::Iterator it(Message::DefaultMessenger()->Printers()); it.More(); it.Next()) {
      saved_.emplace_back(it.Value(), it.Value()->GetTraceLevel());
      it.Value()->SetTraceLevel(Message_Fail);
    }
  }
  ~QuietMessages() {
    for (auto& [printer, level] : saved_) printer->SetTraceLevel(level);
  }
  QuietMessages(const QuietMessages&) = delete;
  QuietMessages& operator=(const QuietMessages&) = delete;

 private:
  std::vector<std::pair<Handle(Message_Printer), Message_Gravity>> saved_;
};

Status write_step_tmp(const TopoDS_Shape& shape, const std::string& tmp, const std::string& path,
                      const StepWriteOptions& opt) {
  std::lock_guard<std::mutex> lock(step_mutex());
  QuietMessages quiet(opt.quiet);
  STEPControl_Writer writer;
  if (!Interface_Static::SetCVal("write.step.schema", opt.schema.c_str()))
    return Error(ErrorKind::InvalidValue, path + ": STEP schema '" + opt.schema + "' is not known to OpenCASCADE");
  Interface_Static::SetCVal("write.step.unit", "MM");
  Interface_Static::SetCVal("write.step.product.name", opt.product_name.c_str());
  const IFSelect_ReturnStatus t = writer.Transfer(shape, STEPControl_AsIs);
  if (t != IFSelect_RetDone)
    return Error(ErrorKind::Geometry, path + ": STEP transfer of the solid: " + status_name(t));
  const IFSelect_ReturnStatus w = writer.Write(tmp.c_str());
  if (w != IFSelect_RetDone) return Error(ErrorKind::Io, path + ": STEP write: " + status_name(w));
  return {};
}

}  // namespace

Status write_step(const CadSolid& solid, const std::string& path, const StepWriteOptions& opt) {
  if (solid.empty()) return Error(ErrorKind::InvalidValue, path + ": no solid to write");
  const TopoDS_Shape& shape = cad_shape(solid);
  return write_file_atomic_via_path(path, [&](const std::string& tmp) -> Status {
    try {
      return write_step_tmp(shape, tmp, path, opt);
    } catch (const Standard_Failure& e) {
      return Error(ErrorKind::Geometry, path + ": STEP write: " + occt_message(e));
    } catch (const std::exception& e) {
      return Error(ErrorKind::Generic, path + ": STEP write: " + e.what());
    }
  });
}

namespace {

Expected<TriMesh> tessellate_impl(const CadSolid& solid, const TessellateOptions& opt) {
  const Box3d& b = solid.bounds();
  const double diag = b.empty() ? 0.0 : norm(b.size());
  if (!(diag > 0)) return Error(ErrorKind::Geometry, "tessellate: the solid has no extent");
  BRepBuilderAPI_Copy copy(cad_shape(solid), /*copyGeom=*/true, /*copyMesh=*/false);
  if (!copy.IsDone()) return Error(ErrorKind::Geometry, "tessellate: copying the shape failed");
  const TopoDS_Shape shape = copy.Shape();
  auto meshed = mesh_shape(shape, std::max(1e-9, opt.relative_deflection) * diag, opt.angular_deflection,
                           /*parallel=*/false, opt.relative_weld_tolerance * diag);
  if (!meshed) return Error(ErrorKind::Geometry, "tessellate: " + meshed.error().message);
  if (meshed->untriangulated > 0)
    return Error(ErrorKind::Geometry, "tessellate: " + std::to_string(meshed->untriangulated) + " faces have no triangulation");
  return std::move(meshed->mesh);
}

}  // namespace

Expected<TriMesh> tessellate(const CadSolid& solid, const TessellateOptions& opt) {
  if (solid.empty()) return Error(ErrorKind::InvalidValue, "tessellate: no solid");
  try {
    return tessellate_impl(solid, opt);
  } catch (const Standard_Failure& e) {
    return Error(ErrorKind::Geometry, "tessellate: " + occt_message(e));
  }
}

Status write_stl(const CadSolid& solid, const std::string& path, const TessellateOptions& opt) {
  Expected<TriMesh> mesh = tessellate(solid, opt);
  if (!mesh) return mesh.error().context(path);
  return write_mesh(path, *mesh);
}

}  // namespace prismcad
