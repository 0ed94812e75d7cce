# Checksums shared by the framework's file formats (MCAP, the runtime's record log).
hitch_add_library(hitch_checksum
  SOURCES crc32.cpp
  AGGREGATE)

hitch_add_test(hitch_checksum_test
  SOURCES test/crc32_test.cpp
  DEPS hitch_checksum)
