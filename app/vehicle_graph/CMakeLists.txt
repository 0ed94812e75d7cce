# The vehicle graph as a process (hitch run): the vehicle's component types
# (app/vehicle_components) on the deployment's devices, with DDS telemetry and operator commands.
if(NOT CycloneDDS_FOUND)
  return()
endif()

hitch_add_library(hitch_vehicle_graph
  SOURCES graph_deployment.cpp graph_vehicle.cpp telemetry.cpp telemetry_components.cpp operator_gateway.cpp
          operator_request.cpp vehicle_replay.cpp
  DEPS hitch_vehicle_components hitch_runtime hitch_dds hitch_vehicle_io hitch_reference hitch_control_stack hitch_operator
       fmt::fmt yaml-cpp Threads::Threads
  AGGREGATE)

hitch_add_test(hitch_vehicle_graph_test
  SOURCES test/graph_deployment_test.cpp test/telemetry_test.cpp test/graph_lockstep_test.cpp test/operator_request_test.cpp
  DEPS hitch_vehicle_graph hitch_hil_pxi hitch_test_support
  LABELS dds)
target_compile_definitions(hitch_vehicle_graph_test PRIVATE
  HITCH_DEPLOYMENTS_DIR="${CMAKE_SOURCE_DIR}/deployments")
