# The vehicle's CAN receivers and the candump decoder over the DBC codec (contracts/dbc).
hitch_add_library(hitch_can_bus
  SOURCES can_receiver.cpp candump_decoder.cpp
  DEPS hitch_dbc hitch_can_transport fmt::fmt nlohmann_json::nlohmann_json
  AGGREGATE)

hitch_add_test(can_bus_test
  SOURCES test/can_receiver_test.cpp test/candump_decoder_test.cpp
  DEPS hitch_can_bus hitch_test_support)

hitch_add_fuzz_target(dbc_parser_fuzz
  SOURCES fuzz/dbc_parser_fuzz.cpp
  DEPS hitch_can_bus
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/dbc_corpus)

hitch_add_fuzz_target(can_frame_decode_fuzz
  SOURCES fuzz/can_frame_decode_fuzz.cpp
  DEPS hitch_can_bus
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/frame_corpus)
target_compile_definitions(can_frame_decode_fuzz PRIVATE HITCH_DBC_PATH="${CMAKE_SOURCE_DIR}/schemas/hitch.dbc")

# The CLI over a short recorded session of hitch.dbc traffic with four faults at its end.
add_test(NAME can.cli_decode_prints_verdicts
  COMMAND hitch can decode --dbc ${CMAKE_SOURCE_DIR}/schemas/hitch.dbc ${CMAKE_CURRENT_SOURCE_DIR}/test/data/session.log)
set_tests_properties(can.cli_decode_prints_verdicts PROPERTIES
  PASS_REGULAR_EXPRESSION "\"message\":\"HitchAngle\",\"checksum\":\"mismatch\",\"counter\":\"not_checked\",\"verdict\":\"bad_checksum\"")
add_test(NAME can.cli_decode_refuses_missing_dbc
  COMMAND hitch can decode --dbc ${CMAKE_CURRENT_SOURCE_DIR}/test/data/no-such.dbc ${CMAKE_CURRENT_SOURCE_DIR}/test/data/session.log)
set_tests_properties(can.cli_decode_refuses_missing_dbc PROPERTIES WILL_FAIL TRUE)
