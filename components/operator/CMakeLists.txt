# What runs beside the controller graph for the operator: authenticated operator commands,
# the supervisor's own process (controller watch over DDS, standby stop over its own CAN)
# and the monitor's snapshot.
if(NOT CycloneDDS_FOUND)
  return()
endif()

hitch_add_library(hitch_operator
  SOURCES key_file.cpp command_auth.cpp command_sender.cpp standby_stop.cpp controller_watch.cpp
          supervisor_process.cpp monitor_snapshot.cpp
  DEPS hitch_dds hitch_can_bus hitch_can_transport OpenSSL::Crypto fmt::fmt nlohmann_json::nlohmann_json yaml-cpp
  AGGREGATE)

hitch_add_test(hitch_operator_test
  SOURCES test/key_file_test.cpp test/command_auth_test.cpp test/standby_stop_test.cpp test/supervisor_config_test.cpp
  DEPS hitch_operator hitch_test_support)
target_compile_definitions(hitch_operator_test PRIVATE HITCH_DBC_PATH="${CMAKE_SOURCE_DIR}/schemas/hitch.dbc"
  HITCH_SHIPPED_DDS_YAML="${CMAKE_SOURCE_DIR}/framework/dds/hitch-dds.yaml")
