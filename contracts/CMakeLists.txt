# hitch_contracts: the enums several parts share (modes, controller sets and their one
# mapping, solve status, fix quality). Headers only, no behaviour beyond names and mappings.
hitch_add_library(hitch_contracts HEADER_ONLY AGGREGATE)

hitch_add_test(contracts_test
  SOURCES test/contracts_test.cpp
  DEPS hitch_contracts)

add_subdirectory(dbc)
add_subdirectory(path)
add_subdirectory(supervisor)
