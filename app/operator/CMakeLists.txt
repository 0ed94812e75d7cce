# The operator station: sending authenticated commands and the monitor's snapshot of the
# vehicle's DDS topics (`hitch command`, `hitch monitor`).
if(NOT CycloneDDS_FOUND)
  return()
endif()

hitch_add_library(hitch_operator_station
  SOURCES command_sender.cpp monitor_snapshot.cpp
  DEPS hitch_operator hitch_dds fmt::fmt nlohmann_json::nlohmann_json
  AGGREGATE)
