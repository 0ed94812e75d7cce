# hitch_vehicle_supervisor: the supervisor as a runtime component of the vehicle graph.
hitch_add_library(hitch_vehicle_supervisor
  SOURCES supervisor_component.cpp
  DEPS hitch_supervisor hitch_vehicle_ports hitch_runtime
  AGGREGATE)
