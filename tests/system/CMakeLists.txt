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
  HITCH_GRAPH_DEPLOYMENT="${CMAKE_SOURCE_DIR}/components/vehicle_graph/deployments/hil-realtime.yaml"
  HITCH_SYSTEM_SCENARIO="${CMAKE_SOURCE_DIR}/tests/system/data/short-drive.yaml")
add_dependencies(system_test hitch)
