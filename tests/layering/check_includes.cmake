# Layering check (run by ctest): core/ must not include GL, GLFW or ImGui headers; heavy third-party
# headers stay in the adapter folders that wrap them (docs/ARCHITECTURE.md sections 2 and 6).
#   torch      only in core/net
#   slvs.h     only in core/sketch/solver_slvs.cpp
#   OCCT       only in core/cad
#   VTK        only in core/mesh
# Invoked as: cmake -DSRC=<source dir> -P check_includes.cmake
file(GLOB_RECURSE core_files "${SRC}/core/*.h" "${SRC}/core/*.hpp" "${SRC}/core/*.cpp" "${SRC}/core/*.cc")
set(failures "")
foreach(f ${core_files})
  file(RELATIVE_PATH rel "${SRC}" "${f}")
  file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${lines})
    if(line MATCHES "[<\"](GL/|GLES|GLFW/|glad/|imgui|EGL/|epoxy/)")
      string(APPEND failures "  ${rel}: GUI header in core: ${line}\n")
    endif()
    if(line MATCHES "[<\"](torch/|ATen/|c10/)" AND NOT rel MATCHES "^core/net/")
      string(APPEND failures "  ${rel}: torch header outside core/net: ${line}\n")
    endif()
    if(line MATCHES "[<\"]slvs\\.h[>\"]" AND NOT rel STREQUAL "core/sketch/solver_slvs.cpp")
      string(APPEND failures "  ${rel}: slvs.h outside core/sketch/solver_slvs.cpp: ${line}\n")
    endif()
    if(line MATCHES "[<\"](Standard_|BRep|TopoDS|TopExp|TopAbs|gp_|Geom|GC_|STEPControl|IFSelect|BOPAlgo|GProp|Poly_|TopLoc|ShapeFix|ShapeAnalysis|TColgp|Interface_|XSControl|StlAPI|BRepMesh|Precision|TopTools|BRepBuilderAPI|BRepPrimAPI|BRepAlgoAPI|BRepCheck|BRepGProp|Bnd_)" AND NOT rel MATCHES "^core/cad/")
      string(APPEND failures "  ${rel}: OCCT header outside core/cad: ${line}\n")
    endif()
    if(line MATCHES "[<\"]vtk[A-Z]" AND NOT rel MATCHES "^core/mesh/")
      string(APPEND failures "  ${rel}: VTK header outside core/mesh: ${line}\n")
    endif()
    if(rel MATCHES "\\.(h|hpp)$" AND line MATCHES "[<\"](torch/|slvs\\.h|vtk[A-Z]|Standard_|TopoDS|nlohmann/json\\.hpp)")
      list(APPEND heavy_headers "${rel}")
    endif()
  endforeach()
endforeach()
# A header that includes a heavy third-party header is internal to its folder: no file outside that
# folder may include it (public headers use the standard library and our types).
if(heavy_headers)
  list(REMOVE_DUPLICATES heavy_headers)
  file(GLOB_RECURSE all_files "${SRC}/core/*.h" "${SRC}/core/*.cpp" "${SRC}/app/*.h" "${SRC}/app/*.cpp"
       "${SRC}/render/*.h" "${SRC}/render/*.cpp" "${SRC}/ui/*.h" "${SRC}/ui/*.cpp" "${SRC}/tests/*.h" "${SRC}/tests/*.cpp")
  foreach(h ${heavy_headers})
    get_filename_component(hdir "${h}" DIRECTORY)
    foreach(f ${all_files})
      file(RELATIVE_PATH frel "${SRC}" "${f}")
      get_filename_component(fdir "${frel}" DIRECTORY)
      if(NOT fdir STREQUAL hdir)
        file(STRINGS "${f}" inc REGEX "#[ \t]*include[ \t]*\"${h}\"")
        if(inc)
          string(APPEND failures "  ${frel}: includes ${h}, a header with heavy third-party includes, from outside ${hdir}\n")
        endif()
      endif()
    endforeach()
  endforeach()
endif()

if(failures)
  message(FATAL_ERROR "Layering violations:\n${failures}")
endif()
list(LENGTH core_files n)
message(STATUS "layering: ${n} core files checked, no violations")
