# MCAP files (the container of Foxglove and ROS 2 bags): a writer to the MCAP specification.
hitch_add_library(hitch_mcap
  SOURCES mcap_writer.cpp
  DEPS hitch_checksum
  AGGREGATE)

hitch_add_test(hitch_mcap_test
  SOURCES test/mcap_writer_test.cpp
  DEPS hitch_mcap)
