# The component runtime: ports, lifecycle, rate groups, clocks, deadlines, watchdogs, events,
# record and replay. Knows nothing of the vehicle.
set(deployment_schema ${CMAKE_SOURCE_DIR}/schemas/deployment.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${deployment_schema})
file(READ ${deployment_schema} HITCH_DEPLOYMENT_SCHEMA_JSON)
configure_file(deployment_schema.hpp.in ${CMAKE_BINARY_DIR}/generated/framework/runtime/deployment_schema.hpp @ONLY)

hitch_add_library(hitch_runtime
  SOURCES
    builtin_components.cpp chain_deployment.cpp clock.cpp component.cpp deployment.cpp event.cpp event_log.cpp execution_order.cpp port.cpp
    realtime.cpp record_log.cpp registry.cpp replay.cpp runtime.cpp runtime_build.cpp worker.cpp
  DEPS hitch_config hitch_checksum yaml-cpp Threads::Threads
  AGGREGATE)

hitch_add_test(hitch_runtime_test
  SOURCES
    test/test_components.cpp test/port_test.cpp test/lifecycle_test.cpp test/deployment_test.cpp
    test/scheduler_test.cpp test/deadline_test.cpp test/watchdog_test.cpp test/event_test.cpp
    test/allocation_test.cpp test/replay_test.cpp test/realtime_test.cpp test/builtin_components_test.cpp
  DEPS hitch_runtime hitch_test_support)
