prismcad_add_test(test_document SOURCES test_document.cpp LIBS pc_document)
