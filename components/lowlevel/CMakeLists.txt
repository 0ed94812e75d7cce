hitch_add_library(hitch_lowlevel
  SOURCES pid.cpp steering_loop.cpp speed_cascade.cpp
  AGGREGATE)

hitch_add_test(lowlevel_test
  SOURCES test/pid_test.cpp test/steering_loop_test.cpp test/speed_cascade_test.cpp
  DEPS hitch_lowlevel hitch_test_support)
