# Node tests with Foxglove's official clients (package.json, installed by scripts/setup-debian.sh
# with npm ci). Skipped with a message when node or the installed packages are missing.
find_program(HITCH_NODE node)
if(NOT HITCH_NODE)
  message(STATUS "node not found: the Foxglove client tests are skipped")
  return()
endif()

add_test(NAME foxglove.node_run_mcap
  COMMAND ${HITCH_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/run_mcap.test.mjs)
add_test(NAME foxglove.node_bridge_during_realtime_hil
  COMMAND ${HITCH_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/bridge.test.mjs)
set_tests_properties(foxglove.node_run_mcap PROPERTIES
  ENVIRONMENT "HITCH_BIN=$<TARGET_FILE:hitch>"
  TIMEOUT 120
  LABELS node)
# A real-time HIL, the vehicle graph and the bridge: serial, it uses the shipped deployment's
# DDS domain (as the README's bench sequence does).
set_tests_properties(foxglove.node_bridge_during_realtime_hil PROPERTIES
  ENVIRONMENT "HITCH_BIN=$<TARGET_FILE:hitch>;HITCH_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  TIMEOUT 180
  RUN_SERIAL TRUE
  LABELS node)

# The bench page in headless Chromium during a real-time HIL (skips without /usr/bin/chromium).
add_test(NAME foxglove.chromium_bench_page_stops_the_vehicle
  COMMAND ${HITCH_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/page.test.mjs)
set_tests_properties(foxglove.chromium_bench_page_stops_the_vehicle PROPERTIES
  ENVIRONMENT "HITCH_BIN=$<TARGET_FILE:hitch>;HITCH_SOURCE_DIR=${CMAKE_SOURCE_DIR};HITCH_SCREENSHOT=${CMAKE_CURRENT_BINARY_DIR}/bench-page.png"
  TIMEOUT 180
  RUN_SERIAL TRUE
  LABELS node)

# hitch foxglove's operator calls under DDS Security (its own vehicle, partition and DDS domain).
add_test(NAME foxglove.node_operator_calls_under_dds_security
  COMMAND ${HITCH_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/secure_commands.test.mjs)
set_tests_properties(foxglove.node_operator_calls_under_dds_security PROPERTIES
  ENVIRONMENT "HITCH_BIN=$<TARGET_FILE:hitch>;HITCH_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  TIMEOUT 60
  LABELS node)
