# Tests of the DeepCAD / Fusion 360 Gallery importers: parsing (core/data, no OCCT: also in the
# training-only build), building and voxelizing (core/cad/sequence_build), and `prismcad import`
# end to end (app/cmd_import.cpp compiled into the test with its CLI11 registration).
if(TARGET pc_data)
  prismcad_add_test(test_import_parse SOURCES test_import_parse.cpp LIBS pc_data)
endif()
if(TARGET pc_cad AND TARGET pc_data)
  prismcad_add_test(test_sequence_build SOURCES test_sequence_build.cpp LIBS pc_cad pc_data pc_voxel)
  prismcad_add_bench(bench_import SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_import.cpp LIBS pc_cad pc_data)
endif()
if(TARGET pc_input AND TARGET pc_cad AND TARGET CLI11::CLI11)
  prismcad_add_test(test_cmd_import
    SOURCES test_cmd_import.cpp ${PRISMCAD_SOURCE_DIR}/app/cmd_import.cpp
    LIBS pc_input pc_cad pc_data pc_voxel CLI11::CLI11)
endif()
