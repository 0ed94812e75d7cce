# hitch_gps_receiver: one RTK receiver on its serial line as a runtime component.
hitch_add_library(hitch_gps_receiver
  SOURCES gps_receiver.cpp
  DEPS hitch_gps hitch_vehicle_ports hitch_runtime
  AGGREGATE)

# Tested against the HIL's receiver emulator on a pseudo-terminal, in lockstep as the HIL runs it.
hitch_add_test(gps_receiver_test SOURCES test/gps_receiver_test.cpp DEPS hitch_gps_receiver hitch_hil_pxi)
