# The standby supervisor process (`hitch supervisor`): it watches the controller graph over
# DDS and stops the vehicle over its own CAN channel when the graph goes silent.
if(NOT CycloneDDS_FOUND)
  return()
endif()

hitch_add_library(hitch_standby_supervisor
  SOURCES standby_stop.cpp controller_watch.cpp supervisor_process.cpp
  DEPS hitch_operator hitch_dds hitch_can_bus hitch_can_transport fmt::fmt yaml-cpp
  AGGREGATE)

hitch_add_test(hitch_standby_supervisor_test
  SOURCES test/standby_stop_test.cpp test/supervisor_config_test.cpp
  DEPS hitch_standby_supervisor hitch_test_support)
target_compile_definitions(hitch_standby_supervisor_test PRIVATE HITCH_DBC_PATH="${CMAKE_SOURCE_DIR}/schemas/hitch.dbc"
  HITCH_SHIPPED_DDS_YAML="${CMAKE_SOURCE_DIR}/framework/dds/hitch-dds.yaml")
