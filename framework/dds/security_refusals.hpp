#pragma once
// The remote participants Cyclone's security plugins refused, by certificate subject. A
// refused participant never reaches the application (no sample, no discovery data): the
// plugins say so only in Cyclone's log ("Begin handshake reply failed: Certificate not valid:
// error: certificate revoked; subject: /O=tractor-7/OU=operator/CN=carol"). watch() installs
// a log sink that keeps writing every message to stderr as Cyclone's default sink does and
// picks those lines out; take() hands each refused subject once to the process that reports
// it (the standby supervisor's Event and log).
#include <string>
#include <vector>

namespace hitch::dds {

struct SecurityRefusal {
  std::string subject;  // "CN=carol,OU=operator,O=tractor-7"
  std::string reason;   // the plugin's text, "certificate revoked"
};

class SecurityRefusals {
 public:
  // Process-wide: Cyclone has one log sink.
  static void watch();
  // The refusals seen since the last call, each (subject, reason) once per process.
  static std::vector<SecurityRefusal> take();
  // Parses one Cyclone log line; false when it is not a handshake refusal naming a subject.
  static bool parse(const std::string& line, SecurityRefusal& out);
};

}  // namespace hitch::dds
