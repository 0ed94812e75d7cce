# Operator command authentication, shared by the sender (app/operator), the vehicle's gateway
# (app/vehicle_graph) and the standby supervisor (supervisor/standby): the key file and the
# signature over a command.
if(NOT CycloneDDS_FOUND)
  return()
endif()

hitch_add_library(hitch_operator
  SOURCES key_file.cpp command_auth.cpp
  DEPS hitch_dds OpenSSL::Crypto fmt::fmt
  AGGREGATE)

hitch_add_test(hitch_operator_test
  SOURCES test/key_file_test.cpp test/command_auth_test.cpp
  DEPS hitch_operator hitch_test_support)
