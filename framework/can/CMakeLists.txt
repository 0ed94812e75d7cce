# CAN transports: the interface, SocketCAN, the userspace broker bus, the in-process lockstep
# bus, fault injection and candump logs. Frames only: the DBC lives in components/can_bus.
hitch_add_library(hitch_can_transport
  SOURCES can_transport.cpp can_error_frame.cpp can_socket_calls.cpp socketcan_transport.cpp can_fault_injector.cpp
          inprocess_can_bus.cpp userspace_can_bus.cpp candump_log.cpp can_bus_off_recovery.cpp
          recovering_can_transport.cpp emulated_bus_off.cpp
  AGGREGATE)

hitch_add_test(can_transport_test
  SOURCES test/can_error_frame_test.cpp test/socketcan_transport_test.cpp test/socketcan_recovery_test.cpp
          test/can_frame_compat_test.cpp
          test/can_fault_injector_test.cpp test/inprocess_can_bus_test.cpp
          test/userspace_can_bus_test.cpp test/candump_log_test.cpp test/can_bus_off_recovery_test.cpp
          test/recovering_can_transport_test.cpp
  DEPS hitch_can_transport hitch_test_support)

hitch_add_fuzz_target(candump_reader_fuzz
  SOURCES fuzz/candump_reader_fuzz.cpp
  DEPS hitch_can_transport
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
