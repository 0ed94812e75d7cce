# NMEA 0183 parser, serial RTK receiver driver, WGS-84/ENU conversion (sdd.md).
hitch_add_library(hitch_gps
  SOURCES nmea_fields.cpp nmea_parser.cpp nmea_decoders.cpp nmea_framer.cpp receiver_fix.cpp satellite_view.cpp
          serial_port.cpp serial_gps_driver.cpp enu.cpp
  AGGREGATE)

# JSON lines for `hitch gps decode` (off the real-time path).
hitch_add_library(hitch_gps_log
  SOURCES nmea_log_decoder.cpp
  DEPS hitch_gps nlohmann_json::nlohmann_json fmt::fmt
  AGGREGATE)

hitch_add_test(gps_nmea_test
  SOURCES test/nmea_fields_test.cpp test/nmea_parser_test.cpp test/nmea_receiver_formats_test.cpp test/nmea_framer_test.cpp
          test/receiver_fix_test.cpp
  DEPS hitch_gps hitch_test_support)
hitch_add_test(gps_enu_test SOURCES test/enu_test.cpp DEPS hitch_gps)
hitch_add_test(gps_serial_test SOURCES test/serial_gps_driver_test.cpp test/serial_recovery_test.cpp DEPS hitch_gps hitch_test_support)
hitch_add_test(gps_log_test
  SOURCES test/nmea_log_decoder_test.cpp test/gpsd_corpus_test.cpp test/gns_fix_corpus_test.cpp test/satellite_view_test.cpp
  DEPS hitch_gps_log nlohmann_json::nlohmann_json)

hitch_add_fuzz_target(gps_nmea_fuzz
  SOURCES fuzz/nmea_fuzz.cpp
  DEPS hitch_gps
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)

# The CLI end to end on a log written for hitch: JSON lines out, rejections counted on stderr.
add_test(NAME gps.cli_decode_prints_json_lines
  COMMAND $<TARGET_FILE:hitch> gps decode ${CMAKE_CURRENT_SOURCE_DIR}/test/data/mixed.nmea)
set_tests_properties(gps.cli_decode_prints_json_lines PROPERTIES
  PASS_REGULAR_EXPRESSION "\\{\"type\":\"GGA\",\"talker\":\"GN\",\"time\":\"12:35:19.000\",\"lat\":48.1173")
add_test(NAME gps.cli_decode_counts_rejections
  COMMAND $<TARGET_FILE:hitch> gps decode ${CMAKE_CURRENT_SOURCE_DIR}/test/data/mixed.nmea)
set_tests_properties(gps.cli_decode_counts_rejections PROPERTIES
  PASS_REGULAR_EXPRESSION "bad checksum: 1\n  missing checksum: 1\n  unknown sentence: 1")
add_test(NAME gps.cli_decode_missing_file_fails
  COMMAND $<TARGET_FILE:hitch> gps decode ${CMAKE_CURRENT_SOURCE_DIR}/test/data/no-such-file.nmea)
set_tests_properties(gps.cli_decode_missing_file_fails PROPERTIES WILL_FAIL TRUE)
