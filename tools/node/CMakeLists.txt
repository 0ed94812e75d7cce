# Node tests with Foxglove's official clients (package.json, installed by scripts/setup-debian.sh
# with npm ci). Skipped with a message when node or the installed packages are missing.
find_program(HITCH_NODE node)
if(NOT HITCH_NODE)
  message(STATUS "node not found: the Foxglove client tests are skipped")
  return()
endif()

add_test(NAME foxglove.node_run_mcap
  COMMAND ${HITCH_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/run_mcap.test.mjs)
set_tests_properties(foxglove.node_run_mcap PROPERTIES
  ENVIRONMENT "HITCH_BIN=$<TARGET_FILE:hitch>"
  TIMEOUT 120
  LABELS node)
