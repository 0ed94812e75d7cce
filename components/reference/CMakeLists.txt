hitch_add_library(hitch_reference
  SOURCES tracking_reference.cpp
  DEPS hitch_path
  AGGREGATE)

hitch_add_test(reference_test
  SOURCES test/tracking_reference_test.cpp
  DEPS hitch_reference hitch_test_support)

# hitch_reference_component: the reference as a runtime component of the vehicle graph.
hitch_add_library(hitch_reference_component
  SOURCES reference_component.cpp
  DEPS hitch_reference hitch_vehicle_ports hitch_runtime
  AGGREGATE)
