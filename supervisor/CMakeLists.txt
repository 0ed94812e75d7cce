# hitch_supervisor: monitors, mode arbitration and the safe stop's speed profile.
set(supervisor_schema ${CMAKE_SOURCE_DIR}/schemas/supervisor.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${supervisor_schema})
file(READ ${supervisor_schema} HITCH_SUPERVISOR_SCHEMA_JSON)
configure_file(supervisor_schema.hpp.in ${CMAKE_BINARY_DIR}/generated/supervisor/supervisor_schema.hpp @ONLY)

hitch_add_library(hitch_supervisor
  SOURCES
    fault_policy.cpp fault_table.cpp mode_arbiter.cpp ride_through_limits.cpp stop_ramp.cpp supervisor.cpp
    supervisor_config.cpp supervisor_config_loader.cpp supervisor_names.cpp
    monitors/actuator_monitor.cpp monitors/can_monitor.cpp monitors/constraint_monitor.cpp
    monitors/estimator_monitor.cpp monitors/gps_monitor.cpp monitors/health_monitor.cpp
    monitors/input_monitor.cpp monitors/solver_monitor.cpp monitors/stuck_sensor_monitor.cpp
  DEPS hitch_contracts hitch_supervisor_contract hitch_config yaml-cpp
  AGGREGATE)

hitch_add_test(supervisor_test
  SOURCES test/api_test.cpp test/transition_test.cpp test/recovery_test.cpp test/stuck_sensor_test.cpp
    test/config_loader_test.cpp
    test/ride_through_test.cpp test/allocation_test.cpp test/actuator_node_test.cpp test/actuator_response_test.cpp test/gps_gated_test.cpp test/fault_subject_test.cpp
    test/restart_test.cpp
  DEPS hitch_supervisor hitch_test_support Eigen3::Eigen)
add_subdirectory(standby)
