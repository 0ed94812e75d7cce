# Several processes over real Cyclone DDS on loopback: telemetry, the supervisor's watch of
# the controller process (kill -9), plan exchange, and operator commands.
if(NOT CycloneDDS_FOUND)
  return()
endif()

add_executable(hitch_dds_node dds_node.cpp)
target_link_libraries(hitch_dds_node PRIVATE hitch_warnings hitch_operator hitch_dds)

hitch_add_test(dds_process_test
  SOURCES telemetry_round_trip_test.cpp supervisor_watch_test.cpp operator_command_test.cpp plan_exchange_test.cpp monitor_test.cpp
  DEPS hitch_dds hitch_operator
  LABELS dds
  TIMEOUT 60)
target_compile_definitions(dds_process_test PRIVATE
  HITCH_DDS_NODE="$<TARGET_FILE:hitch_dds_node>" HITCH_DBC_PATH="${CMAKE_SOURCE_DIR}/schemas/hitch.dbc")
add_dependencies(dds_process_test hitch_dds_node)
