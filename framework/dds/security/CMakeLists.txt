# DDS Security for hitch's participants: the vehicle's CAs and signed documents (made with
# the openssl tool), the checks of an identity directory, and the Cyclone <Security> element.
find_package(EXPAT REQUIRED)

hitch_add_library(hitch_dds_security
  SOURCES openssl_cli.cpp access_documents.cpp vehicle_pki.cpp identity.cpp cyclone_security_config.cpp
  DEPS OpenSSL::Crypto EXPAT::EXPAT fmt::fmt
  AGGREGATE)

hitch_add_test(hitch_dds_security_test
  SOURCES test/vehicle_pki_test.cpp
  DEPS hitch_dds_security
  LABELS dds)
