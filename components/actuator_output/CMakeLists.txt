# hitch_actuator_output: the actuator CAN commands as a runtime component.
hitch_add_library(hitch_actuator_output
  SOURCES actuator_output.cpp
  DEPS hitch_can_sensor_input hitch_vehicle_io hitch_vehicle_ports hitch_runtime
  AGGREGATE)
