# A JSON-Schema subset validator over yaml-cpp nodes, for deployment and scenario files.
hitch_add_library(hitch_config
  SOURCES schema_validator.cpp
  DEPS yaml-cpp
  AGGREGATE)

hitch_add_test(hitch_config_test
  SOURCES test/schema_validator_test.cpp
  DEPS hitch_config)
