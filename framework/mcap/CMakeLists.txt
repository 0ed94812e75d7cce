# MCAP files (the container of Foxglove and ROS 2 bags): a writer to the MCAP specification.
hitch_add_library(hitch_mcap
  SOURCES crc32.cpp mcap_writer.cpp
  AGGREGATE)

hitch_add_test(hitch_mcap_test
  SOURCES test/mcap_writer_test.cpp
  DEPS hitch_mcap)
