# pc_align: the part's own frame from its surface normals (principal_frame.h), and rotating meshes
# into it and back. Plain C++ on TriMesh: no OCCT, VTK or torch.
add_library(pc_align STATIC
  principal_frame.cpp
)
target_link_libraries(pc_align PUBLIC pc_common pc_mesh)
