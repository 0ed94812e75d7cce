# hitch_app_hil_run: the vehicle graph as the HIL's vehicle under test.
set(hil_lockstep ${CMAKE_SOURCE_DIR}/deployments/hil-lockstep.yaml)
set(hil_realtime ${CMAKE_SOURCE_DIR}/deployments/hil-realtime-inprocess.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${hil_lockstep} ${hil_realtime})
file(READ ${hil_lockstep} HIL_LOCKSTEP_TEXT)
file(READ ${hil_realtime} HIL_REALTIME_TEXT)
configure_file(hil_deployments.hpp.in ${CMAKE_BINARY_DIR}/generated/app/hil_run/hil_deployments.hpp @ONLY)

hitch_add_library(hitch_app_hil_run
  SOURCES hil_vehicle.cpp hil_replay.cpp controller_coupling.cpp
  DEPS hitch_vehicle_components hitch_hil_run hitch_hil_pxi hitch_runtime hitch_supervisor
  AGGREGATE)

hitch_add_test(app_hil_run_test
  SOURCES test/controller_coupling_test.cpp
  DEPS hitch_app_hil_run hitch_hil_plant hitch_model)
