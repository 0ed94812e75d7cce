# End to end with real processes on loopback Cyclone DDS: the HIL in real time with an external
# vehicle (hitch hil run --realtime --vehicle external), the vehicle graph (hitch run
# --deployment), the standby supervisor (hitch supervisor), hitch monitor and hitch command.
if(NOT CycloneDDS_FOUND)
  return()
endif()

hitch_add_test(system_test
  SOURCES system_processes.cpp graph_kill_test.cpp graph_operator_test.cpp
  DEPS nlohmann_json::nlohmann_json
  LABELS dds
  TIMEOUT 90)
target_compile_definitions(system_test PRIVATE
  HITCH_CLI="$<TARGET_FILE:hitch>"
  HITCH_DBC_PATH="${CMAKE_SOURCE_DIR}/schemas/hitch.dbc"
  HITCH_GRAPH_DEPLOYMENT="${CMAKE_SOURCE_DIR}/deployments/hil-realtime.yaml"
  HITCH_SYSTEM_SCENARIO="${CMAKE_SOURCE_DIR}/tests/system/data/short-drive.yaml")
add_dependencies(system_test hitch)

# The README's bench sequence, its lines read from README.md and run as written (HIL alone,
# hitch run --io-base, hitch supervisor --io-base, hitch monitor --once --json). Serial: it
# uses the shipped deployment's DDS domain.
add_test(NAME system.readme_bench_sequence_runs_as_written
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_bench_sequence.py ${CMAKE_SOURCE_DIR} $<TARGET_FILE:hitch>
          ${CMAKE_CURRENT_BINARY_DIR}/readme_bench_sequence)
set_tests_properties(system.readme_bench_sequence_runs_as_written PROPERTIES
  TIMEOUT 180 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "PASS")

# The same processes with DDS Security on: the spoofing attack during a kill, operators named
# by their certificates, a revoked operator refused.
hitch_add_test(system_security_test
  SOURCES system_processes.cpp secure_graph_test.cpp
  DEPS nlohmann_json::nlohmann_json
  LABELS dds
  TIMEOUT 150)
target_compile_definitions(system_security_test PRIVATE
  HITCH_CLI="$<TARGET_FILE:hitch>"
  HITCH_SECURE_NODE="$<TARGET_FILE:hitch_secure_node>"
  HITCH_DBC_PATH="${CMAKE_SOURCE_DIR}/schemas/hitch.dbc"
  HITCH_GRAPH_DEPLOYMENT="${CMAKE_SOURCE_DIR}/deployments/hil-realtime.yaml"
  HITCH_SYSTEM_SCENARIO="${CMAKE_SOURCE_DIR}/tests/system/data/short-drive.yaml")
add_dependencies(system_security_test hitch hitch_secure_node)

# hitch run --record FILE against the real-time HIL, stopped by SIGTERM, then hitch replay FILE:
# identical, and a truncated record refused. Serial: it uses the shipped deployment's DDS domain.
add_test(NAME system.vehicle_record_replays_identically
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/vehicle_record_replay.py ${CMAKE_SOURCE_DIR} $<TARGET_FILE:hitch>
          ${CMAKE_CURRENT_BINARY_DIR}/vehicle_record_replay)
set_tests_properties(system.vehicle_record_replays_identically PROPERTIES
  TIMEOUT 240 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "PASS")
