# hitch_control_stack: estimator (NMHE), reference, controller sets and low-level loops in one control path.
hitch_add_library(hitch_control_stack
  SOURCES sensor_window.cpp controller_set.cpp control_stack.cpp
  DEPS hitch_nmhe hitch_nmpc hitch_reference hitch_lowlevel hitch_model hitch_ocp
  AGGREGATE)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC bug 105593 (Eigen's AVX-512 reductions under -march=native), as in components/ocp.
  target_compile_options(hitch_control_stack PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
endif()

hitch_add_test(control_stack_test
  SOURCES test/control_stack_test.cpp test/control_stack_loop_test.cpp
  DEPS hitch_control_stack hitch_test_support)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(control_stack_test PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
endif()
