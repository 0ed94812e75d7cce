hitch_add_library(hitch_lowlevel
  SOURCES pid.cpp steering_loop.cpp speed_cascade.cpp
  AGGREGATE)

hitch_add_test(lowlevel_test
  SOURCES test/pid_test.cpp test/steering_loop_test.cpp test/speed_cascade_test.cpp
  DEPS hitch_lowlevel hitch_test_support)

# hitch_lowlevel_component: the low-level loops as a runtime component of the vehicle graph.
hitch_add_library(hitch_lowlevel_component
  SOURCES lowlevel_component.cpp
  DEPS hitch_lowlevel hitch_control_stack hitch_vehicle_ports hitch_runtime
  AGGREGATE)
