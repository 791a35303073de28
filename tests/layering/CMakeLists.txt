add_test(NAME layering_includes
  COMMAND ${CMAKE_COMMAND} -DSRC=${PRISMCAD_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
# The check must be able to fail: a fixture tree with a core header that includes GL.
add_test(NAME layering_includes_detects_violation
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/fixture_bad -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties(layering_includes_detects_violation PROPERTIES WILL_FAIL TRUE)
# No two headers define a type of the same name (one-definition rule), and the check can fail.
add_test(NAME layering_type_names
  COMMAND ${CMAKE_COMMAND} -DSRC=${PRISMCAD_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_type_names.cmake)
add_test(NAME layering_type_names_detects_duplicate
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/fixture_dup_types -P ${CMAKE_CURRENT_SOURCE_DIR}/check_type_names.cmake)
set_tests_properties(layering_type_names_detects_duplicate PROPERTIES WILL_FAIL TRUE)
