# The vehicle side of hitch's I/O: the two RTK receivers over serial lines, the CAN sensor
# inputs and actuator outputs over any CanTransport (docs/pxi.md). The same code runs on the
# vehicle (real serial ports, SocketCAN) and against the HIL (pseudo-terminals, userspace or
# in-process bus).
hitch_add_library(hitch_vehicle_io
  SOURCES gps_link.cpp cyclic_frame_sender.cpp can_sensor_link.cpp can_actuator_link.cpp io_settings.cpp
  DEPS hitch_gps hitch_can_bus hitch_can_transport yaml-cpp
  AGGREGATE)

hitch_add_test(vehicle_io_can_test SOURCES test/can_links_test.cpp test/io_settings_test.cpp DEPS hitch_vehicle_io hitch_test_support)
# The GPS link is tested against the HIL's receiver emulator on pseudo-terminals, as it runs there.
hitch_add_test(vehicle_io_gps_test SOURCES test/gps_link_test.cpp DEPS hitch_vehicle_io hitch_hil_pxi)
