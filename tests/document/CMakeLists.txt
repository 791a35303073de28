prismcad_add_test(test_document SOURCES test_document.cpp LIBS pc_document)
prismcad_add_test(test_document_heads SOURCES test_document_heads.cpp LIBS pc_document)
prismcad_add_test(test_document_stress SOURCES test_document_stress.cpp LIBS pc_document)
prismcad_add_test(test_document_reconstruct SOURCES test_document_reconstruct.cpp LIBS pc_document)
# 10,000 random commands with the shipped network, index and templates (about 3 minutes in Release on an
# idle 2-core machine); under the sanitizers 2,000 (every command kind still).
prismcad_add_test(test_document_stress_pipeline SOURCES test_document_stress_pipeline.cpp LIBS pc_document)
if(PRISMCAD_SANITIZE)
  target_compile_definitions(test_document_stress_pipeline PRIVATE PRISMCAD_STRESS_COMMANDS=2000)
endif()
prismcad_add_test(test_document_frame SOURCES test_document_frame.cpp LIBS pc_document)
prismcad_add_test(test_document_fine SOURCES test_document_fine.cpp LIBS pc_document)
