# One CMake target per folder. Dependencies run one way; see DESIGN.md section 3.
add_subdirectory(common)
foreach(mod voxel mesh input recipe model sketch data net infer cad eval document)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()
