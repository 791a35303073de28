#pragma once
// Numbers in messages and reports: the shortest form with a given number of significant digits
// (printf's %g), as the repair, relation and refinement reports print them.

#include <cstdio>
#include <string>

namespace prismcad {

inline std::string format_sig(double v, int digits = 4) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace prismcad
