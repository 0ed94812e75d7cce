# hitch_demo: the closed loop behind `hitch demo` (paper path, nominal plant, NMPC set-ups).
hitch_add_library(hitch_demo
  SOURCES nominal_plant.cpp run_statistics.cpp closed_loop.cpp
  DEPS hitch_control_stack hitch_reference
  AGGREGATE)

hitch_add_test(demo_test
  SOURCES test/nominal_plant_test.cpp test/run_statistics_test.cpp test/closed_loop_test.cpp
  DEPS hitch_demo)
