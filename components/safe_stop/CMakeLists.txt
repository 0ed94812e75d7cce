# hitch_safe_stop: the safe-stop controller and its runtime component (the stop's commands).
hitch_add_library(hitch_safe_stop
  SOURCES safe_stop_controller.cpp safe_stop_component.cpp
  DEPS hitch_supervisor hitch_reference hitch_vehicle_ports hitch_runtime
  AGGREGATE)

hitch_add_test(safe_stop_test
  SOURCES test/safe_stop_controller_test.cpp test/safe_stop_component_test.cpp
  DEPS hitch_safe_stop hitch_test_support)
