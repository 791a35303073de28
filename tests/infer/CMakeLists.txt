if(TARGET pc_infer)
  prismcad_add_test(test_infer SOURCES test_head_selection.cpp LIBS pc_infer)
endif()
