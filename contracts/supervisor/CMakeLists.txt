# hitch_supervisor_contract: what the supervisor publishes and what its readers (the vehicle
# graph's telemetry, the HIL's judge, recorder and run.mcap) name: its faults and actions, its
# events, its modes, its output and the measured signals it publishes with it.
hitch_add_library(hitch_supervisor_contract
  SOURCES fault.cpp supervisor_event.cpp
  DEPS hitch_contracts
  AGGREGATE)
