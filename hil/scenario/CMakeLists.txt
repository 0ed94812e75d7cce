# hitch_hil_scenario: HIL scenario files, validated against schemas/scenario.schema.json.
set(scenario_schema ${CMAKE_SOURCE_DIR}/schemas/scenario.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scenario_schema})
file(READ ${scenario_schema} HITCH_SCENARIO_SCHEMA_JSON)
configure_file(scenario_schema.hpp.in ${CMAKE_BINARY_DIR}/generated/hil/scenario/scenario_schema.hpp @ONLY)
# A scenario's supervisor.config is checked against the supervisor's file format.
set(supervisor_schema ${CMAKE_SOURCE_DIR}/schemas/supervisor.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${supervisor_schema})
file(READ ${supervisor_schema} HITCH_SUPERVISOR_SCHEMA_JSON)
configure_file(supervisor_config_schema.hpp.in ${CMAKE_BINARY_DIR}/generated/hil/scenario/supervisor_config_schema.hpp @ONLY)

hitch_add_library(hitch_hil_scenario
  SOURCES scenario.cpp fault_spec.cpp fault_reader.cpp utc_time.cpp
  DEPS hitch_config hitch_path hitch_contracts yaml-cpp
  AGGREGATE)
