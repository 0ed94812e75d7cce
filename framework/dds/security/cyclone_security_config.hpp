#pragma once
// The <Security> element of a Cyclone DDS 0.10 configuration for one identity: Debian's
// plugins (libdds_security_auth, _ac, _crypto from libddsc0debian) and the identity's files
// as file: URIs. with_security() puts it into a whole configuration's <Domain>.
#include <optional>
#include <string>

#include "framework/dds/security/identity.hpp"

namespace hitch::dds::security {

std::string security_element(const IdentityFiles& files);

// `config_xml` with the <Security> element added inside its <Domain ...> element; nullopt
// when the text has no </Domain> or already has a <Security> element.
std::optional<std::string> with_security(const std::string& config_xml, const IdentityFiles& files);

}  // namespace hitch::dds::security
