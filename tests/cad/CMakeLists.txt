# STEP input tests (core/cad/step_read). The test writes a face-only STEP file with OCCT itself.
prismcad_add_test(test_step_read SOURCES test_step_read.cpp
  LIBS pc_cad pc_mesh TKernel TKMath TKBRep TKTopAlgo TKXSBase TKSTEP)
