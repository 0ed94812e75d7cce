#include "framework/dds/security/cyclone_security_config.hpp"

#include <fmt/core.h>

namespace hitch::dds::security {

namespace {

std::string uri(const std::string& path) { return "file:" + path; }

}  // namespace

std::string security_element(const IdentityFiles& files) {
  const std::string crl = files.crl.empty() ? std::string() : fmt::format("        <CRL>{}</CRL>\n", uri(files.crl));
  return fmt::format(
      "    <Security>\n"
      "      <Authentication>\n"
      "        <Library path=\"dds_security_auth\" initFunction=\"init_authentication\" finalizeFunction=\"finalize_authentication\"/>\n"
      "        <IdentityCA>{}</IdentityCA>\n"
      "        <IdentityCertificate>{}</IdentityCertificate>\n"
      "        <PrivateKey>{}</PrivateKey>\n"
      "{}"
      "      </Authentication>\n"
      "      <AccessControl>\n"
      "        <Library path=\"dds_security_ac\" initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\"/>\n"
      "        <PermissionsCA>{}</PermissionsCA>\n"
      "        <Governance>{}</Governance>\n"
      "        <Permissions>{}</Permissions>\n"
      "      </AccessControl>\n"
      "      <Cryptographic>\n"
      "        <Library path=\"dds_security_crypto\" initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\"/>\n"
      "      </Cryptographic>\n"
      "    </Security>\n",
      uri(files.identity_ca), uri(files.certificate), uri(files.private_key), crl, uri(files.permissions_ca),
      uri(files.governance), uri(files.permissions));
}

std::optional<std::string> with_security(const std::string& config_xml, const IdentityFiles& files) {
  if (config_xml.find("<Security") != std::string::npos) return std::nullopt;
  const std::size_t end = config_xml.rfind("</Domain>");
  if (end == std::string::npos) return std::nullopt;
  std::string out = config_xml;
  out.insert(end, security_element(files) + "  ");
  return out;
}

}  // namespace hitch::dds::security
