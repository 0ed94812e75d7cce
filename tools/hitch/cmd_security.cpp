// `hitch security init DIR --vehicle NAME`, `add-operator NAME`, `revoke NAME`: the vehicle's
// DDS Security material (framework/dds/security/vehicle_pki.hpp, docs/security.md).
// Exit code: 0 done, 2 bad input or a failed step (the message names the file or the step).
#include <fmt/core.h>

#include <ctime>
#include <memory>
#include <string>

#include "framework/dds/security/vehicle_pki.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

namespace security = hitch::dds::security;

struct SecurityOptions {
  std::string dir;
  std::string vehicle;
  std::string protection = "encrypt";
  std::string partition = "hitch";
  std::string name;
  int days = 0;
};

int run_init(const SecurityOptions& options) {
  security::InitOptions init;
  init.vehicle = options.vehicle;
  init.partition = options.partition;
  if (!security::parse_protection(options.protection, init.protection)) {
    fmt::print(stderr, "hitch security init: --protection '{}': sign or encrypt\n", options.protection);
    return 2;
  }
  if (options.days > 0) init.identity_days = options.days;
  std::string error;
  if (!security::init_vehicle(options.dir, init, error)) {
    fmt::print(stderr, "hitch security init: {}\n", error);
    return 2;
  }
  fmt::print("vehicle {} in {}: identity and permissions CAs in {}/ca (keep that directory off the vehicle),\n"
             "governance ({}), an identity per process role:",
             init.vehicle, options.dir, options.dir, security::protection_name(init.protection));
  for (const std::string& role : security::process_roles()) fmt::print(" {}", role);
  fmt::print("\nadd operators with: hitch security add-operator NAME --dir {}\n", options.dir);
  return 0;
}

int run_add_operator(const SecurityOptions& options) {
  const int days = options.days > 0 ? options.days : 90;
  const std::time_t now = std::time(nullptr);
  std::string error;
  if (!security::add_operator(options.dir, options.name, now - 60, now + static_cast<std::time_t>(days) * 86400, error)) {
    fmt::print(stderr, "hitch security add-operator: {}\n", error);
    return 2;
  }
  fmt::print("operator {} for {} days in {} (copy that directory to the operator's machine only)\n", options.name, days,
             security::operator_directory(options.dir, options.name));
  return 0;
}

int run_revoke(const SecurityOptions& options) {
  std::string error;
  if (!security::revoke_identity(options.dir, options.name, error)) {
    fmt::print(stderr, "hitch security revoke: {}\n", error);
    return 2;
  }
  fmt::print("{} revoked: its permissions deny everything and its certificate is on {}/ca/crl.pem;\n"
             "copy crl.pem into every identity directory on the vehicle (it is already in those under {})\n",
             options.name, options.dir, options.dir);
  return 0;
}

const bool registered = hitch::cli::register_command(
    "security", "DDS Security: create a vehicle's CAs and identities, add operators, revoke", [](CLI::App& sub) {
      auto options = std::make_shared<SecurityOptions>();
      sub.require_subcommand(1);
      CLI::App* init = sub.add_subcommand("init", "Create DIR with the vehicle's CAs, governance and process identities");
      init->add_option("dir", options->dir, "directory to create (must not hold a vehicle)")->required();
      init->add_option("--vehicle", options->vehicle, "vehicle name: a-z, 0-9, - and _")->required();
      init->add_option("--protection", options->protection, "encrypt (commands and plans encrypted) or sign")
          ->capture_default_str();
      init->add_option("--partition", options->partition, "the deployment's dds.partition; every grant is for it")
          ->capture_default_str();
      init->add_option("--days", options->days, "validity of the process identities in days (default 365)");
      init->callback([options] { hitch::cli::set_exit_code(run_init(*options)); });

      CLI::App* add = sub.add_subcommand("add-operator", "Issue an operator's identity, granted OperatorCommand");
      add->add_option("name", options->name, "operator name: a-z, 0-9, - and _")->required();
      add->add_option("--dir", options->dir, "the vehicle's security directory")->required();
      add->add_option("--days", options->days, "validity in days (default 90)");
      add->callback([options] { hitch::cli::set_exit_code(run_add_operator(*options)); });

      CLI::App* revoke = sub.add_subcommand("revoke", "Revoke an operator (or a process role): CRL and deny-all permissions");
      revoke->add_option("name", options->name, "operator or role name")->required();
      revoke->add_option("--dir", options->dir, "the vehicle's security directory")->required();
      revoke->callback([options] { hitch::cli::set_exit_code(run_revoke(*options)); });
    });

}  // namespace
