# hitch_supervisor: monitors, mode arbitration and the safe-stop controller (issue 6).
set(supervisor_schema ${CMAKE_SOURCE_DIR}/schemas/supervisor.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${supervisor_schema})
file(READ ${supervisor_schema} HITCH_SUPERVISOR_SCHEMA_JSON)
configure_file(supervisor_schema.hpp.in ${CMAKE_BINARY_DIR}/generated/supervisor/supervisor_schema.hpp @ONLY)

hitch_add_library(hitch_supervisor
  SOURCES fault.cpp
  DEPS hitch_reference hitch_config yaml-cpp
  AGGREGATE)

hitch_add_test(supervisor_test
  SOURCES test/api_test.cpp
  DEPS hitch_supervisor hitch_test_support)
