#include "framework/dds/security/identity.hpp"

#include <expat.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

namespace hitch::dds::security {

namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const noexcept { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Crl = std::unique_ptr<X509_CRL, Deleter<X509_CRL, X509_CRL_free>>;

std::string openssl_reason() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "no detail from OpenSSL";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

bool readable_file(const std::string& path, std::string& error) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    error = path + ": " + std::strerror(errno);
    return false;
  }
  if (!S_ISREG(info.st_mode)) {
    error = path + ": not a regular file";
    return false;
  }
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot be read: " + std::strerror(errno);
    return false;
  }
  return true;
}

Bio open_file(const std::string& path, std::string& error) {
  if (!readable_file(path, error)) return nullptr;
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) error = path + ": cannot be opened: " + openssl_reason();
  return bio;
}

Cert load_certificate(const std::string& path, std::string& error) {
  Bio bio = open_file(path, error);
  if (!bio) return nullptr;
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) error = path + ": not a PEM certificate: " + openssl_reason();
  return cert;
}

std::string subject_of(X509* cert) {
  const X509_NAME* name = X509_get_subject_name(cert);
  std::string text;
  // Most specific first, as DDS Security permissions write it (RFC 4514 order).
  for (int i = X509_NAME_entry_count(name) - 1; i >= 0; --i) {
    const X509_NAME_ENTRY* entry = X509_NAME_get_entry(name, i);
    const char* key = OBJ_nid2sn(OBJ_obj2nid(X509_NAME_ENTRY_get_object(entry)));
    const ASN1_STRING* value = X509_NAME_ENTRY_get_data(entry);
    if (!text.empty()) text += ",";
    text += std::string(key) + "=" +
            std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(value)), static_cast<std::size_t>(ASN1_STRING_length(value)));
  }
  return text;
}

// "CN=a, O=b" and "O=b,CN=a" name the same subject: compare as a sorted set of pairs.
std::vector<std::string> name_parts(const std::string& subject) {
  std::vector<std::string> parts;
  std::stringstream in(subject);
  std::string part;
  while (std::getline(in, part, ',')) {
    part.erase(0, part.find_first_not_of(' '));
    while (!part.empty() && part.back() == ' ') part.pop_back();
    if (!part.empty()) parts.push_back(part);
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

// The signed content of an S/MIME document, verified against the permissions CA.
std::optional<std::string> verified_content(const std::string& path, X509_STORE* permissions_ca,
                                            const std::string& ca_path, std::string& error) {
  Bio bio = open_file(path, error);
  if (!bio) return std::nullopt;
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) {
    error = path + ": not an S/MIME signed document: " + openssl_reason();
    return std::nullopt;
  }
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, permissions_ca, content.get(), out.get(), PKCS7_TEXT) != 1) {
    error = path + ": signature does not verify against the permissions CA " + ca_path + ": " + openssl_reason();
    return std::nullopt;
  }
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

// What the checks need from an XML document: element paths with their text.
struct XmlScan {
  std::vector<std::string> path;
  std::string text;
  std::vector<std::pair<std::string, std::string>> leaves;  // "dds/permissions/grant/subject_name" -> text
  std::string root;
};

void on_start(void* user, const XML_Char* name, const XML_Char**) {
  auto* scan = static_cast<XmlScan*>(user);
  if (scan->path.empty()) scan->root = name;
  scan->path.emplace_back(name);
  scan->text.clear();
}

void on_end(void* user, const XML_Char*) {
  auto* scan = static_cast<XmlScan*>(user);
  std::string joined;
  for (const std::string& part : scan->path) joined += (joined.empty() ? "" : "/") + part;
  std::string text = scan->text;
  text.erase(0, text.find_first_not_of(" \t\r\n"));
  while (!text.empty() && std::strchr(" \t\r\n", text.back()) != nullptr) text.pop_back();
  scan->leaves.emplace_back(joined, text);
  scan->path.pop_back();
  scan->text.clear();
}

void on_text(void* user, const XML_Char* s, int len) { static_cast<XmlScan*>(user)->text.append(s, static_cast<std::size_t>(len)); }

std::optional<XmlScan> scan_xml(const std::string& text, const std::string& path, std::string& error) {
  XML_Parser parser = XML_ParserCreate(nullptr);
  XmlScan scan;
  XML_SetUserData(parser, &scan);
  XML_SetElementHandler(parser, on_start, on_end);
  XML_SetCharacterDataHandler(parser, on_text);
  const bool ok = XML_Parse(parser, text.data(), static_cast<int>(text.size()), 1) == XML_STATUS_OK;
  if (!ok) {
    error = path + ":" + std::to_string(XML_GetCurrentLineNumber(parser)) + ": malformed XML in the signed document: " +
            XML_ErrorString(XML_GetErrorCode(parser));
  }
  XML_ParserFree(parser);
  if (!ok) return std::nullopt;
  return scan;
}

// "YYYY-MM-DDTHH:MM:SS" (UTC, optionally with a trailing Z) to seconds since the epoch.
std::optional<std::time_t> parse_utc(const std::string& text) {
  std::tm parts{};
  std::istringstream in(text);
  in >> std::get_time(&parts, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return std::nullopt;
  return timegm(&parts);
}

std::string utc_text(std::time_t t) {
  char text[32];
  std::tm parts{};
  gmtime_r(&t, &parts);
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &parts);
  return text;
}

}  // namespace

IdentityFiles identity_files(const std::string& directory) {
  IdentityFiles files;
  files.directory = directory;
  files.identity_ca = directory + "/identity_ca.pem";
  files.certificate = directory + "/cert.pem";
  files.private_key = directory + "/key.pem";
  files.permissions_ca = directory + "/permissions_ca.pem";
  files.governance = directory + "/governance.p7s";
  files.permissions = directory + "/permissions.p7s";
  struct stat info {};
  if (::stat((directory + "/crl.pem").c_str(), &info) == 0) files.crl = directory + "/crl.pem";
  return files;
}

std::string certificate_subject(const std::string& path, std::string& error) {
  Cert cert = load_certificate(path, error);
  return cert ? subject_of(cert.get()) : std::string();
}

std::optional<VerifiedIdentity> verify_identity(const std::string& directory, std::string& error) {
  struct stat info {};
  if (::stat(directory.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
    error = directory + ": no such identity directory (create it with hitch security init)";
    return std::nullopt;
  }
  VerifiedIdentity identity;
  identity.files = identity_files(directory);
  const IdentityFiles& files = identity.files;

  Cert identity_ca = load_certificate(files.identity_ca, error);
  if (!identity_ca) return std::nullopt;
  Cert certificate = load_certificate(files.certificate, error);
  if (!certificate) return std::nullopt;
  Cert permissions_ca = load_certificate(files.permissions_ca, error);
  if (!permissions_ca) return std::nullopt;

  Bio key_bio = open_file(files.private_key, error);
  if (!key_bio) return std::nullopt;
  Key key(PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
  if (!key) {
    error = files.private_key + ": not a PEM private key (or one with a password): " + openssl_reason();
    return std::nullopt;
  }
  if (X509_check_private_key(certificate.get(), key.get()) != 1) {
    ERR_clear_error();
    error = files.private_key + ": private key does not match the certificate " + files.certificate;
    return std::nullopt;
  }

  // The certificate: issued by the identity CA, valid now, not on the CA's revocation list.
  Store identity_store(X509_STORE_new());
  X509_STORE_add_cert(identity_store.get(), identity_ca.get());
  if (!files.crl.empty()) {
    Bio crl_bio = open_file(files.crl, error);
    if (!crl_bio) return std::nullopt;
    Crl crl(PEM_read_bio_X509_CRL(crl_bio.get(), nullptr, nullptr, nullptr));
    if (!crl) {
      error = files.crl + ": not a PEM certificate revocation list: " + openssl_reason();
      return std::nullopt;
    }
    X509_STORE_add_crl(identity_store.get(), crl.get());
    X509_STORE_set_flags(identity_store.get(), X509_V_FLAG_CRL_CHECK);
  }
  StoreCtx context(X509_STORE_CTX_new());
  X509_STORE_CTX_init(context.get(), identity_store.get(), certificate.get(), nullptr);
  if (X509_verify_cert(context.get()) != 1) {
    const int code = X509_STORE_CTX_get_error(context.get());
    error = files.certificate + ": " + X509_verify_cert_error_string(code) + " (subject " + subject_of(certificate.get()) +
            ", identity CA " + files.identity_ca + (files.crl.empty() ? "" : ", revocation list " + files.crl) + ")";
    ERR_clear_error();
    return std::nullopt;
  }
  identity.subject = subject_of(certificate.get());

  // Both documents: signed by the permissions CA.
  Store permissions_store(X509_STORE_new());
  X509_STORE_add_cert(permissions_store.get(), permissions_ca.get());
  const auto governance = verified_content(files.governance, permissions_store.get(), files.permissions_ca, error);
  if (!governance) return std::nullopt;
  const auto governance_scan = scan_xml(*governance, files.governance, error);
  if (!governance_scan) return std::nullopt;
  const bool has_rules = std::any_of(governance_scan->leaves.begin(), governance_scan->leaves.end(), [](const auto& leaf) {
    return leaf.first == "dds/domain_access_rules/domain_rule/topic_access_rules/topic_rule/topic_expression";
  });
  if (governance_scan->root != "dds" || !has_rules) {
    error = files.governance + ": not a DDS Security governance document (no dds/domain_access_rules with topic rules)";
    return std::nullopt;
  }

  const auto permissions = verified_content(files.permissions, permissions_store.get(), files.permissions_ca, error);
  if (!permissions) return std::nullopt;
  const auto permissions_scan = scan_xml(*permissions, files.permissions, error);
  if (!permissions_scan) return std::nullopt;
  // Grants in document order: subject_name, then validity/not_before and not_after.
  std::string grant_subject;
  std::string not_before;
  bool found = false;
  for (const auto& [path, text] : permissions_scan->leaves) {
    if (path == "dds/permissions/grant/subject_name") grant_subject = text;
    if (path == "dds/permissions/grant/validity/not_before") not_before = text;
    if (path != "dds/permissions/grant/validity/not_after") continue;
    if (name_parts(grant_subject) != name_parts(identity.subject)) continue;
    found = true;
    const auto from = parse_utc(not_before);
    const auto until = parse_utc(text);
    if (!from || !until) {
      error = files.permissions + ": grant for " + grant_subject + ": validity dates are not YYYY-MM-DDTHH:MM:SS";
      return std::nullopt;
    }
    const std::time_t now = std::time(nullptr);
    if (now < *from || now > *until) {
      error = files.permissions + ": grant for " + grant_subject + " is valid from " + not_before + " to " + text +
              ", not now (" + utc_text(now) + ")";
      return std::nullopt;
    }
    identity.permissions_until = text;
    break;
  }
  if (!found) {
    error = files.permissions + ": no grant names the subject " + identity.subject + " of " + files.certificate;
    return std::nullopt;
  }
  return identity;
}

}  // namespace hitch::dds::security
