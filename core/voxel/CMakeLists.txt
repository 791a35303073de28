# pc_voxel: voxel grids, their file formats (npy, binvox), distance transforms, rounding, normalisation.
# No VTK/OCCT/torch/GL here: it builds with PRISMCAD_TRAIN_ONLY too (.vti lives in core/mesh).
add_library(pc_voxel STATIC
  distance_transform.cpp
  grid_validate.cpp
  npy_io.cpp
  binvox_io.cpp
  voxel_format.cpp
  rounding.cpp
  normalize.cpp
  axis_permutation.cpp
  occupancy.cpp
  fine_grid.cpp
  sdf_cylinders.cpp
)
target_link_libraries(pc_voxel PUBLIC pc_common PRIVATE nlohmann_json::nlohmann_json)
