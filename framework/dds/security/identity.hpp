#pragma once
// One process's DDS Security identity: a directory that `hitch security init` (or
// `add-operator`) wrote, holding the identity CA, the process's certificate and private key,
// the permissions CA, the governance and the process's permissions (both S/MIME-signed by the
// permissions CA) and, once someone was revoked, the identity CA's revocation list.
//
// verify_identity checks, before Cyclone sees them, what Cyclone's plugins would refuse, so a
// bad file stops the process with its name instead of a participant that fails to be created:
// every file present and readable; the certificate issued by the identity CA, in its validity
// and not revoked; the private key the certificate's; both documents' signatures by the
// permissions CA; the governance well-formed XML; a grant in the permissions naming the
// certificate's subject, in its validity now.
#include <optional>
#include <string>

namespace hitch::dds::security {

struct IdentityFiles {
  std::string directory;
  std::string identity_ca;     // identity_ca.pem
  std::string certificate;     // cert.pem
  std::string private_key;     // key.pem
  std::string permissions_ca;  // permissions_ca.pem
  std::string governance;      // governance.p7s
  std::string permissions;     // permissions.p7s
  std::string crl;             // crl.pem, empty when the directory has none
};

// The file names inside `directory` (crl set only when crl.pem exists).
IdentityFiles identity_files(const std::string& directory);

struct VerifiedIdentity {
  IdentityFiles files;
  std::string subject;           // the certificate's subject as the permissions name it: "CN=graph,O=tractor-7"
  std::string permissions_until;  // the grant's not_after, UTC
};

// Errors read "FILE: what is wrong".
std::optional<VerifiedIdentity> verify_identity(const std::string& directory, std::string& error);

// The subject of a PEM certificate file, "CN=...,O=..." (most specific first); empty on error.
std::string certificate_subject(const std::string& path, std::string& error);

}  // namespace hitch::dds::security
