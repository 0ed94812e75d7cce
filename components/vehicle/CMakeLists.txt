# hitch_vehicle: the vehicle's control loop without the HIL (docs/pxi.md): the I/O links, the
# control stack and the supervisor, one tick per 10 ms. No dependency on hil/.
hitch_add_library(hitch_vehicle
  SOURCES vehicle_loop.cpp
  DEPS hitch_vehicle_io hitch_control_stack hitch_supervisor
  AGGREGATE)

# Tested against the HIL's PXI devices and rich plant in lockstep, as it runs there.
hitch_add_test(vehicle_loop_test
  SOURCES test/vehicle_loop_test.cpp
  DEPS hitch_vehicle hitch_hil_pxi hitch_test_support)
