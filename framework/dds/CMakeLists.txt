# Distribution over Cyclone DDS: the topic types generated from schemas/*.idl, participants
# with the loopback configuration, QoS profiles from the deployment, and the RT bridge.
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: framework/dds, components/operator and tests/dds are skipped")
  return()
endif()

idlc_generate(TARGET hitch_dds_idl
  FILES
    ${CMAKE_SOURCE_DIR}/schemas/vehicle_state.idl ${CMAKE_SOURCE_DIR}/schemas/control_command.idl
    ${CMAKE_SOURCE_DIR}/schemas/plan.idl ${CMAKE_SOURCE_DIR}/schemas/supervisor_status.idl
    ${CMAKE_SOURCE_DIR}/schemas/health_report.idl ${CMAKE_SOURCE_DIR}/schemas/event.idl
    ${CMAKE_SOURCE_DIR}/schemas/operator_command.idl
    ${CMAKE_SOURCE_DIR}/schemas/distributed.idl
  DEFAULT_EXTENSIBILITY final)

# The generated C is compiled once here, without hitch's warning flags (it is not ours to fix).
add_library(hitch_dds_types STATIC)
target_link_libraries(hitch_dds_types PRIVATE hitch_dds_idl)
target_link_libraries(hitch_dds_types PUBLIC CycloneDDS::ddsc)
target_include_directories(hitch_dds_types SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

set(loopback_xml ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-loopback.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${loopback_xml})
file(READ ${loopback_xml} HITCH_DDS_LOOPBACK_XML)
set(HITCH_DDS_LOOPBACK_PATH ${loopback_xml})
configure_file(loopback_config.hpp.in ${CMAKE_BINARY_DIR}/generated/framework/dds/loopback_config.hpp @ONLY)

add_subdirectory(security)

hitch_add_library(hitch_dds
  SOURCES participant.cpp qos_profile.cpp dds_settings.cpp dds_bridge.cpp dds_port_components.cpp writer_identity.cpp security_refusals.cpp
  DEPS hitch_dds_types hitch_dds_security hitch_runtime yaml-cpp Threads::Threads
  AGGREGATE)

hitch_add_test(hitch_dds_test
  SOURCES test/qos_profile_test.cpp test/dds_settings_test.cpp test/dds_bridge_test.cpp test/dds_port_components_test.cpp test/security_refusals_test.cpp
  DEPS hitch_dds hitch_test_support
  LABELS dds)
