#pragma once
// Adapter-internal OCCT helpers shared by the .cpp files of core/cad (not for use outside it; this
// header includes OCCT): the text of a caught Standard_Failure, and one Boolean operation run with its
// errors turned into an Error.

#include <BRepAlgoAPI_BooleanOperation.hxx>
#include <Standard_Failure.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS_Shape.hxx>

#include <sstream>
#include <string>

#include "core/common/expected.h"

namespace prismcad {

/// "<exception type>" or "<exception type>: <message>" of an OCCT exception.
inline std::string occt_failure_text(const Standard_Failure& e) {
  const char* m = e.GetMessageString();
  return std::string(e.DynamicType()->Name()) + (m && *m ? std::string(": ") + m : std::string());
}

/// The Boolean `Op` (BRepAlgoAPI_Fuse, _Cut, _Common) of `a` with `b`. Errors (Geometry) read
/// "<prefix><name> failed: <OCCT's error report>" or "<prefix><name> did not complete". The result may
/// be an empty shape (the common of disjoint solids); callers decide whether that is an error. `a` and
/// `b` are never modified (non-destructive mode): the same arguments give the same result every time.
template <typename Op>
Expected<TopoDS_Shape> occt_boolean(const TopoDS_Shape& a, const TopoDS_Shape& b, const char* name,
                                    const std::string& prefix, bool parallel, double fuzzy_value) {
  Op op;
  TopTools_ListOfShape args, tools;
  args.Append(a);
  tools.Append(b);
  op.SetArguments(args);
  op.SetTools(tools);
  op.SetRunParallel(parallel);
  // Leave the arguments as they were. By default OCCT's Boolean raises the tolerances of the
  // arguments' vertices and edges in place (and keeps them raised when it then fails), so a shape
  // given twice is not the same shape the second time: the exact IoU's retries after a failed first
  // attempt, and every later score of the same ground truth, then ran on other shapes than the ones
  // given (a turned plate's first score failed, a later one of the same solids succeeded).
  op.SetNonDestructive(Standard_True);
  if (fuzzy_value > 0) op.SetFuzzyValue(fuzzy_value);
  op.Build();
  if (op.HasErrors()) {
    std::ostringstream os;
    op.DumpErrors(os);
    std::string s = os.str();
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return Error(ErrorKind::Geometry, prefix + name + " failed: " + (s.empty() ? std::string("no details") : s));
  }
  if (!op.IsDone()) return Error(ErrorKind::Geometry, prefix + name + " did not complete");
  return op.Shape();
}

}  // namespace prismcad
