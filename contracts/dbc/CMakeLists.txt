# hitch_dbc: the CAN database shared by the vehicle's drivers, the standby supervisor and the
# HIL's emulated nodes: schemas/hitch.dbc parsed into a CanDatabase, the signal codec and the
# E2E checksum. The DBC is the contract between the vehicle and the nodes on its bus.
hitch_add_library(hitch_dbc
  SOURCES can_database.cpp dbc_parser.cpp signal_codec.cpp e2e_checksum.cpp
  AGGREGATE)

hitch_add_test(dbc_test
  SOURCES test/dbc_parser_test.cpp test/signal_codec_test.cpp test/e2e_checksum_test.cpp
          test/hitch_dbc_test.cpp
  DEPS hitch_dbc hitch_test_support)
