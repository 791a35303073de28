#pragma once
// Test inputs at the fine resolution: the cells of an n³ fine input (canonical = recipe frame) whose
// centres a predicate accepts.

#include "core/voxel/fine_occupancy.h"

namespace prismcad::test {

/// The n³ fine input holding the cells whose centres (canonical voxels) `inside(x, y, z)` accepts.
template <typename F>
FineOccupancy fine_cells(int n, F inside) {
  FineOccupancy f(n);
  const double h = f.cell();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        if (inside((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h)) f.set(i, j, k);
  return f;
}

}  // namespace prismcad::test
