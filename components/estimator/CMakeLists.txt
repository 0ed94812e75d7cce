# hitch_estimator: the NMHE as a runtime component of the vehicle graph.
hitch_add_library(hitch_estimator
  SOURCES estimator_component.cpp
  DEPS hitch_nmhe hitch_control_stack hitch_vehicle_ports hitch_runtime
  AGGREGATE)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC bug 105593 (Eigen's AVX-512 reductions under -march=native), as in components/ocp.
  target_compile_options(hitch_estimator PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
endif()

hitch_add_test(estimate_adapter_test
  SOURCES test/estimate_adapter_test.cpp
  DEPS hitch_estimator)
