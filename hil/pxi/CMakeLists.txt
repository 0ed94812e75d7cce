# hitch_hil_pxi: the HIL's emulation of the vehicle's I/O hardware (docs/pxi.md): serial RTK
# receivers on pseudo-terminals, CAN sensor and actuator nodes speaking schemas/hitch.dbc, the
# can.log writer, and the lockstep rig that ties them to the rich plant.
hitch_add_library(hitch_hil_pxi
  SOURCES byte_sinks.cpp nmea_sentence_writer.cpp wgs84_frame.cpp node_frame_sender.cpp gps_receiver_emulator.cpp ecu_command_check.cpp can_actuator_nodes.cpp
          can_sensor_nodes.cpp can_bus_log.cpp pxi_hil.cpp pxi_faults.cpp
  DEPS hitch_hil_plant hitch_hil_scenario hitch_dbc hitch_can_transport
  AGGREGATE)

hitch_add_test(hil_pxi_lockstep_test
  SOURCES test/pxi_lockstep_test.cpp
  DEPS hitch_hil_pxi hitch_vehicle_io hitch_test_support)

hitch_add_test(hil_pxi_devices_test
  SOURCES test/nmea_sentence_writer_test.cpp test/gps_receiver_emulator_test.cpp test/can_nodes_test.cpp
          test/receiver_date_test.cpp test/nmea_cross_check_test.cpp test/node_frame_sender_test.cpp
          test/ecu_command_check_test.cpp
  DEPS hitch_hil_pxi hitch_vehicle_io hitch_gps hitch_test_support)

hitch_add_test(hil_pxi_realtime_test
  SOURCES test/pxi_realtime_test.cpp
  DEPS hitch_hil_pxi hitch_vehicle_io)

hitch_add_test(hil_pxi_faults_test
  SOURCES test/pxi_faults_test.cpp
  DEPS hitch_hil_pxi hitch_vehicle_io hitch_test_support)

# gpsd reads a HIL run's NMEA log with the scenario's start_utc as its date (gpsfake).
add_test(NAME hil.gpsd_reads_hil_nmea_with_its_start_utc
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/gpsd_reads_hil_nmea.py $<TARGET_FILE:hitch>
          ${CMAKE_CURRENT_BINARY_DIR}/gpsd_reads_hil_nmea)
set_tests_properties(hil.gpsd_reads_hil_nmea_with_its_start_utc PROPERTIES TIMEOUT 240 SKIP_REGULAR_EXPRESSION "SKIP:")
