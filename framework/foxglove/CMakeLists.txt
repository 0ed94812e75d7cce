# The channels hitch shows in Foxglove (live over the WebSocket bridge, recorded in run.mcap):
# JSON Schemas of hitch's topics and of Foxglove's well-known types, and their messages.
hitch_add_library(hitch_foxglove_messages
  SOURCES foxglove_schemas.cpp foxglove_messages.cpp
  DEPS nlohmann_json::nlohmann_json
  AGGREGATE)

hitch_add_test(hitch_foxglove_messages_test
  SOURCES test/foxglove_messages_test.cpp
  DEPS hitch_foxglove_messages)
