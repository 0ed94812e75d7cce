#pragma once
// A vehicle's DDS Security material, made with the openssl tool (`hitch security`):
//
//   DIR/ca/                  the two CAs' keys and the identity CA's database: keep off the vehicle
//     identity_ca.{pem,key}  issues every identity certificate, signs the revocation list
//     permissions_ca.{pem,key}  signs the governance and every permissions document
//     governance.{xml,p7s}, crl.pem, openssl.cnf, index.txt, serial, crlnumber, issued/, vehicle, partition
//   DIR/<identity>/          what one process or person needs (verify_identity's files):
//     identity_ca.pem cert.pem key.pem permissions_ca.pem governance.p7s permissions.{xml,p7s} crl.pem
//
// Identities: one per process role (graph, standby, tractor, trailer, monitor, bridge, hil,
// CN=<role>,OU=process,O=<vehicle>) and one per operator (directory operator-<name>,
// CN=<name>,OU=operator,O=<vehicle>).
#include <ctime>
#include <string>

#include "framework/dds/security/access_documents.hpp"

namespace hitch::dds::security {

struct InitOptions {
  std::string vehicle;
  // The deployment's DDS partition (dds.partition): every grant is for it alone.
  std::string partition = "hitch";
  Protection protection = Protection::kEncrypt;
  int ca_days = 3650;
  int identity_days = 365;
};

// Creates DIR (which must not exist or be empty) with both CAs, the governance and every
// process role's identity. Nothing is overwritten; on failure the error names the step.
bool init_vehicle(const std::string& dir, const InitOptions& options, std::string& error);

// The directory of an operator's identity: DIR/operator-<name>.
std::string operator_directory(const std::string& dir, const std::string& name);

// Issues an operator identity valid from `not_before` to `not_after` (UTC seconds); refuses a
// name that already has one.
bool add_operator(const std::string& dir, const std::string& name, std::time_t not_before, std::time_t not_after,
                  std::string& error);

// Revokes an operator (or a process role, by its role name): its certificate goes on the
// identity CA's revocation list, which is copied into every identity directory under DIR, and
// its permissions are rewritten to deny everything and re-signed.
bool revoke_identity(const std::string& dir, const std::string& name, std::string& error);

// True for 1-32 characters of [a-z0-9_-] starting with a letter or digit.
bool valid_identity_name(const std::string& name) noexcept;

}  // namespace hitch::dds::security
