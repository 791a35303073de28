# End-to-end tests of the prismcad command line.
if(TARGET prismcad)
  add_test(NAME cli_end_to_end
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:prismcad> ${PRISMCAD_SOURCE_DIR})
  # prismcad eval: fault injection, kill and resume, shards and merge (issues 7 and 9); about a minute.
  add_test(NAME cli_eval
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_eval_cli.sh $<TARGET_FILE:prismcad> ${PRISMCAD_SOURCE_DIR})
  set_tests_properties(cli_eval PROPERTIES TIMEOUT 600)
  # prismcad eval's design-intent score on DeepCAD fixtures and a synthetic sample (issue 19).
  add_test(NAME cli_eval_intent
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_eval_intent_cli.sh $<TARGET_FILE:prismcad> ${PRISMCAD_SOURCE_DIR})
  set_tests_properties(cli_eval_intent PROPERTIES TIMEOUT 600)
  # The viewer opens a real window: only where Xvfb is available (always in CI, installed by install-deps).
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    add_test(NAME viewer_smoke
      COMMAND ${XVFB_RUN} -a -s "-screen 0 640x480x24" $<TARGET_FILE:prismcad> --frames 5 ${PRISMCAD_ASSETS_DIR}/samples/bracket.npy)
  endif()
endif()
