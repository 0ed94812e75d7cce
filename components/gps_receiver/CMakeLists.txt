# hitch_gps_receiver: one RTK receiver on its serial line as a runtime component.
hitch_add_library(hitch_gps_receiver
  SOURCES gps_receiver.cpp
  DEPS hitch_gps hitch_vehicle_ports hitch_runtime
  AGGREGATE)
