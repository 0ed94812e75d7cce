#include "framework/dds/security/vehicle_pki.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "framework/dds/security/openssl_cli.hpp"

namespace hitch::dds::security {

namespace {

bool exists(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0;
}

bool make_dir(const std::string& path, mode_t mode, std::string& error) {
  if (::mkdir(path.c_str(), mode) != 0 && errno != EEXIST) {
    error = path + ": cannot create directory: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool write_file(const std::string& path, const std::string& text, mode_t mode, std::string& error) {
  {
    std::ofstream out(path, std::ios::trunc);
    out << text;
    if (!out) {
      error = path + ": cannot write: " + std::strerror(errno);
      return false;
    }
  }
  ::chmod(path.c_str(), mode);
  return true;
}

bool read_file(const std::string& path, std::string& text, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  text = buffer.str();
  return true;
}

bool copy_file(const std::string& from, const std::string& to, std::string& error) {
  std::string text;
  return read_file(from, text, error) && write_file(to, text, 0644, error);
}

std::string utc(std::time_t t, const char* format) {
  char text[32];
  std::tm parts{};
  gmtime_r(&t, &parts);
  std::strftime(text, sizeof text, format, &parts);
  return text;
}
std::string xml_time(std::time_t t) { return utc(t, "%Y-%m-%dT%H:%M:%S"); }
std::string openssl_time(std::time_t t) { return utc(t, "%Y%m%d%H%M%SZ"); }

struct Paths {
  std::string root, ca, cnf;
  explicit Paths(const std::string& dir) : root(dir), ca(dir + "/ca"), cnf(dir + "/ca/openssl.cnf") {}
};

std::string openssl_cnf(const std::string& ca_dir) {
  return "# The identity CA's database for `openssl ca`, written by hitch security init.\n"
         "[ ca ]\ndefault_ca = identity_ca\n\n"
         "[ identity_ca ]\n"
         "dir = " + ca_dir + "\n"
         "database = $dir/index.txt\nnew_certs_dir = $dir/issued\n"
         "certificate = $dir/identity_ca.pem\nprivate_key = $dir/identity_ca.key\n"
         "serial = $dir/serial\ncrlnumber = $dir/crlnumber\n"
         "default_md = sha256\ndefault_crl_days = 3650\n"
         "policy = identity_policy\nunique_subject = no\npreserve = yes\n"
         "x509_extensions = identity_extensions\n\n"
         "[ identity_policy ]\norganizationName = supplied\norganizationalUnitName = supplied\ncommonName = supplied\n\n"
         "[ identity_extensions ]\nbasicConstraints = critical,CA:FALSE\n"
         "keyUsage = critical,digitalSignature,keyAgreement\n"
         "subjectKeyIdentifier = hash\nauthorityKeyIdentifier = keyid\n";
}

// A self-signed CA. digitalSignature is needed besides keyCertSign: the permissions CA signs
// S/MIME documents with its own key, and they do not verify without it.
bool make_ca(const Paths& paths, const std::string& name, const std::string& subject, int days, std::string& error) {
  if (!run_openssl({"req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
                    paths.ca + "/" + name + ".key", "-out", paths.ca + "/" + name + ".pem", "-days", std::to_string(days),
                    "-subj", subject, "-addext", "basicConstraints=critical,CA:TRUE", "-addext",
                    "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"},
                   error)) {
    return false;
  }
  ::chmod((paths.ca + "/" + name + ".key").c_str(), 0600);
  return true;
}

bool sign_document(const Paths& paths, const std::string& xml_path, const std::string& p7s_path, std::string& error) {
  return run_openssl({"smime", "-sign", "-text", "-in", xml_path, "-out", p7s_path, "-signer", paths.ca + "/permissions_ca.pem",
                      "-inkey", paths.ca + "/permissions_ca.key"},
                     error);
}

bool write_crl(const Paths& paths, std::string& error) {
  return run_openssl({"ca", "-config", paths.cnf, "-gencrl", "-out", paths.ca + "/crl.pem"}, error);
}

// One line that init wrote into DIR/ca: the vehicle's name or its partition.
std::string read_setting(const Paths& paths, const char* name, std::string& error) {
  std::string value;
  if (!read_file(paths.ca + "/" + name, value, error)) {
    error = paths.root + ": not a directory made by hitch security init (" + error + ")";
    return "";
  }
  while (!value.empty() && value.back() == '\n') value.pop_back();
  return value;
}

// Copies the shared files (CAs, governance, revocation list) into an identity directory.
bool copy_shared(const Paths& paths, const std::string& identity_dir, std::string& error) {
  return copy_file(paths.ca + "/identity_ca.pem", identity_dir + "/identity_ca.pem", error) &&
         copy_file(paths.ca + "/permissions_ca.pem", identity_dir + "/permissions_ca.pem", error) &&
         copy_file(paths.ca + "/governance.p7s", identity_dir + "/governance.p7s", error) &&
         copy_file(paths.ca + "/crl.pem", identity_dir + "/crl.pem", error);
}

bool write_permissions(const Paths& paths, const std::string& identity_dir, const std::string& identity,
                       const std::string& subject, std::time_t not_before, std::time_t not_after, const TopicGrant& grant,
                       std::string& error) {
  const std::string xml_path = identity_dir + "/permissions.xml";
  return write_file(xml_path, permissions_xml(identity, subject, xml_time(not_before), xml_time(not_after), grant), 0644, error) &&
         sign_document(paths, xml_path, identity_dir + "/permissions.p7s", error);
}

bool valid_partition(const std::string& partition) {
  if (partition.empty() || partition.size() > 64) return false;
  for (char c : partition) {
    // No wildcard: a grant must name exactly one partition.
    if (c == '*' || c == '?' || c == '[' || c == ']' || c == '\\' || c <= ' ' || c == '<' || c == '>' || c == '&') return false;
  }
  return true;
}

bool issue_identity(const Paths& paths, const std::string& vehicle, const std::string& identity, const std::string& unit,
                    const std::string& common_name, const TopicGrant& grant, std::time_t not_before, std::time_t not_after,
                    std::string& error) {
  const std::string dir = paths.root + "/" + identity;
  if (exists(dir)) {
    error = dir + ": already exists (revoke it, or remove the directory, first)";
    return false;
  }
  if (!make_dir(dir, 0700, error)) return false;
  const std::string csr = paths.ca + "/issued/" + identity + ".csr";
  if (!run_openssl({"req", "-new", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
                    dir + "/key.pem", "-out", csr, "-subj", "/O=" + vehicle + "/OU=" + unit + "/CN=" + common_name},
                   error)) {
    return false;
  }
  ::chmod((dir + "/key.pem").c_str(), 0600);
  if (!run_openssl({"ca", "-batch", "-config", paths.cnf, "-notext", "-in", csr, "-out", dir + "/cert.pem", "-startdate",
                    openssl_time(not_before), "-enddate", openssl_time(not_after)},
                   error)) {
    return false;
  }
  return write_permissions(paths, dir, identity, subject_name(vehicle, unit, common_name), not_before, not_after, grant,
                           error) &&
         copy_shared(paths, dir, error);
}

std::vector<std::string> identity_directories(const Paths& paths) {
  std::vector<std::string> dirs;
  DIR* handle = ::opendir(paths.root.c_str());
  if (handle == nullptr) return dirs;
  while (const dirent* entry = ::readdir(handle)) {
    const std::string name = entry->d_name;
    if (name == "." || name == ".." || name == "ca") continue;
    if (exists(paths.root + "/" + name + "/cert.pem")) dirs.push_back(paths.root + "/" + name);
  }
  ::closedir(handle);
  return dirs;
}

}  // namespace

bool valid_identity_name(const std::string& name) noexcept {
  if (name.empty() || name.size() > 32 || name[0] == '-' || name[0] == '_') return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_')) return false;
  }
  return true;
}

std::string operator_directory(const std::string& dir, const std::string& name) { return dir + "/operator-" + name; }

bool init_vehicle(const std::string& dir, const InitOptions& options, std::string& error) {
  if (!valid_identity_name(options.vehicle)) {
    error = "--vehicle '" + options.vehicle + "': use 1-32 characters of a-z, 0-9, - and _";
    return false;
  }
  if (!valid_partition(options.partition)) {
    error = "--partition '" + options.partition + "': 1-64 characters, no spaces and no wildcards (* ? [ ])";
    return false;
  }
  if (options.ca_days < 1 || options.identity_days < 1) {
    error = "validity must be at least one day";
    return false;
  }
  const Paths paths(dir);
  if (exists(paths.ca)) {
    error = dir + ": already holds a vehicle's security material (" + paths.ca + " exists); nothing was changed";
    return false;
  }
  if (!make_dir(dir, 0755, error) || !make_dir(paths.ca, 0700, error) || !make_dir(paths.ca + "/issued", 0700, error)) {
    return false;
  }
  // openssl ca needs an absolute directory in its configuration.
  char resolved[4096];
  if (::realpath(paths.ca.c_str(), resolved) == nullptr) {
    error = paths.ca + ": " + std::strerror(errno);
    return false;
  }
  const std::string& vehicle = options.vehicle;
  if (!write_file(paths.cnf, openssl_cnf(resolved), 0600, error) || !write_file(paths.ca + "/index.txt", "", 0600, error) ||
      !write_file(paths.ca + "/serial", "1000\n", 0600, error) || !write_file(paths.ca + "/crlnumber", "1000\n", 0600, error) ||
      !write_file(paths.ca + "/vehicle", vehicle + "\n", 0644, error) ||
      !write_file(paths.ca + "/partition", options.partition + "\n", 0644, error) ||
      !make_ca(paths, "identity_ca", "/O=" + vehicle + "/CN=" + vehicle + " identity CA", options.ca_days, error) ||
      !make_ca(paths, "permissions_ca", "/O=" + vehicle + "/CN=" + vehicle + " permissions CA", options.ca_days, error) ||
      !write_crl(paths, error) ||
      !write_file(paths.ca + "/governance.xml", governance_xml(options.protection), 0644, error) ||
      !sign_document(paths, paths.ca + "/governance.xml", paths.ca + "/governance.p7s", error)) {
    return false;
  }
  const std::time_t now = std::time(nullptr);
  // A minute of slack for clocks that differ a little between the machines of one vehicle.
  const std::time_t from = now - 60;
  const std::time_t until = now + static_cast<std::time_t>(options.identity_days) * 86400;
  for (const std::string& role : process_roles()) {
    if (!issue_identity(paths, vehicle, role, "process", role, role_grant(role, options.partition), from, until, error)) return false;
  }
  return true;
}

bool add_operator(const std::string& dir, const std::string& name, std::time_t not_before, std::time_t not_after,
                  std::string& error) {
  if (!valid_identity_name(name)) {
    error = "operator '" + name + "': use 1-32 characters of a-z, 0-9, - and _";
    return false;
  }
  if (not_after <= not_before) {
    error = "operator '" + name + "': the validity must end after it starts";
    return false;
  }
  const Paths paths(dir);
  const std::string vehicle = read_setting(paths, "vehicle", error);
  const std::string partition = vehicle.empty() ? std::string() : read_setting(paths, "partition", error);
  if (partition.empty()) return false;
  return issue_identity(paths, vehicle, "operator-" + name, "operator", name, operator_grant(name, partition), not_before,
                        not_after, error);
}

bool revoke_identity(const std::string& dir, const std::string& name, std::string& error) {
  const Paths paths(dir);
  const std::string vehicle = read_setting(paths, "vehicle", error);
  if (vehicle.empty()) return false;
  std::string identity_dir = operator_directory(dir, name);
  std::string identity = "operator-" + name;
  std::string unit = "operator";
  if (!exists(identity_dir + "/cert.pem")) {
    identity_dir = dir + "/" + name;
    identity = name;
    unit = "process";
  }
  if (!valid_identity_name(name) || !exists(identity_dir + "/cert.pem")) {
    error = "'" + name + "': no operator or process identity of that name under " + dir;
    return false;
  }
  if (!run_openssl({"ca", "-config", paths.cnf, "-revoke", identity_dir + "/cert.pem"}, error) || !write_crl(paths, error)) {
    return false;
  }
  for (const std::string& each : identity_directories(paths)) {
    if (!copy_file(paths.ca + "/crl.pem", each + "/crl.pem", error)) return false;
  }
  const std::time_t now = std::time(nullptr);
  const std::string common_name = unit == "operator" ? name : identity;
  return write_permissions(paths, identity_dir, identity, subject_name(vehicle, unit, common_name), now - 60, now, TopicGrant{},
                           error);
}

}  // namespace hitch::dds::security
