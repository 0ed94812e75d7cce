# hitch_controllers: the paper's controllers as runtime components of the vehicle graph.
hitch_add_library(hitch_controllers
  SOURCES controller_component.cpp cooperative_controllers.cpp set_controllers.cpp
  DEPS hitch_nmpc hitch_control_stack hitch_vehicle_ports hitch_runtime
  AGGREGATE)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC bug 105593 (Eigen's AVX-512 reductions under -march=native), as in components/ocp.
  target_compile_options(hitch_controllers PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
endif()
