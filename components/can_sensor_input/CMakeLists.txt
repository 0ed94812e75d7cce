# hitch_can_sensor_input: the CAN sensor frames as a runtime component.
hitch_add_library(hitch_can_sensor_input
  SOURCES can_sensor_input.cpp
  DEPS hitch_vehicle_io hitch_vehicle_ports hitch_runtime
  AGGREGATE)
