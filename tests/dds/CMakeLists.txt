# Several processes over real Cyclone DDS on loopback: telemetry, the supervisor's watch of
# the controller process (kill -9), plan exchange, and operator commands.
if(NOT CycloneDDS_FOUND)
  return()
endif()

add_executable(hitch_dds_node dds_node.cpp)
target_link_libraries(hitch_dds_node PRIVATE hitch_warnings hitch_operator hitch_operator_station hitch_standby_supervisor hitch_dds)

hitch_add_test(dds_process_test
  SOURCES telemetry_round_trip_test.cpp supervisor_watch_test.cpp operator_command_test.cpp plan_exchange_test.cpp monitor_test.cpp
  DEPS hitch_dds hitch_dds_security hitch_operator hitch_operator_station hitch_standby_supervisor
  LABELS dds
  TIMEOUT 60)
# The same tests with DDS Security on: each test makes a vehicle for its partition, and every
# process (this one, hitch_dds_node, the supervisor) opens with its role's identity.
gtest_discover_tests(dds_process_test
  DISCOVERY_MODE PRE_TEST
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  TEST_SUFFIX .security_on
  PROPERTIES TIMEOUT 90 LABELS dds ENVIRONMENT HITCH_TEST_DDS_SECURITY=1)
target_compile_definitions(dds_process_test PRIVATE
  HITCH_DDS_NODE="$<TARGET_FILE:hitch_dds_node>" HITCH_DBC_PATH="${CMAKE_SOURCE_DIR}/schemas/hitch.dbc")
add_dependencies(dds_process_test hitch_dds_node)

# The CLI end to end: hitch supervisor, hitch command (accepted, refused, bad key file),
# hitch monitor --once --json.
add_test(NAME dds.cli_supervisor_command_monitor
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.sh $<TARGET_FILE:hitch> $<TARGET_FILE:hitch_dds_node>
          ${CMAKE_SOURCE_DIR}/schemas/hitch.dbc)
set_tests_properties(dds.cli_supervisor_command_monitor PROPERTIES
  TIMEOUT 60 LABELS dds PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:")
# The same with DDS Security on: every process with its own identity.
add_test(NAME dds.cli_supervisor_command_monitor_secure
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.sh $<TARGET_FILE:hitch> $<TARGET_FILE:hitch_dds_node>
          ${CMAKE_SOURCE_DIR}/schemas/hitch.dbc secure)
set_tests_properties(dds.cli_supervisor_command_monitor_secure PROPERTIES
  TIMEOUT 90 LABELS dds PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:")

# DDS Security between processes: granted and refused endpoints, a foreign CA, bad files.
add_executable(hitch_secure_node secure_node.cpp)
target_link_libraries(hitch_secure_node PRIVATE hitch_warnings hitch_dds)
hitch_add_test(dds_security_test
  SOURCES security_test.cpp
  DEPS hitch_dds hitch_dds_security
  LABELS dds
  TIMEOUT 90)
target_compile_definitions(dds_security_test PRIVATE HITCH_SECURE_NODE="$<TARGET_FILE:hitch_secure_node>")
add_dependencies(dds_security_test hitch_secure_node)

# Plan exchange between the tractor and trailer identities with DDS Security on.
add_test(NAME dds.plan_exchange_secure
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/secure_plan_exchange.sh $<TARGET_FILE:hitch> $<TARGET_FILE:hitch_dds_node>
          ${CMAKE_SOURCE_DIR}/framework/dds/hitch-dds.yaml)
set_tests_properties(dds.plan_exchange_secure PROPERTIES
  TIMEOUT 90 LABELS dds PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:")

# SIGINT/SIGTERM, once and twice, to hitch supervisor, hitch monitor and hitch distributed
# trailer: exit 130/143, files whole.
add_test(NAME dds.cli_long_running_commands_exit_cleanly_on_signals
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/signals_end_to_end.sh $<TARGET_FILE:hitch> $<TARGET_FILE:hitch_dds_node>
          ${CMAKE_SOURCE_DIR}/schemas/hitch.dbc)
set_tests_properties(dds.cli_long_running_commands_exit_cleanly_on_signals PROPERTIES
  TIMEOUT 120 LABELS dds PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL:")
