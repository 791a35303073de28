# One CMake target per folder. Dependencies run one way; see docs/ARCHITECTURE.md section 2.
add_subdirectory(common)
if(PRISMCAD_TRAIN_ONLY)
  # prismcad-train needs LibTorch and these plain C++ pieces only (no OCCT, VTK, GL, slvs, NLopt).
  set(core_modules voxel recipe sketch data net)
else()
  set(core_modules voxel mesh align input recipe model sketch data net infer cad eval document)
endif()
foreach(mod ${core_modules})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()
