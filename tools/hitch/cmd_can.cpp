// `hitch can decode --dbc FILE LOG`: the decoded signals of a candump -L log as JSON lines,
// with each frame's DLC, checksum, counter, range and staleness verdicts; the fault counts and
// malformed lines on stderr. Exit status 1 when the DBC or the log cannot be read.
#include <fmt/core.h>

#include <iostream>
#include <memory>
#include <string>

#include "components/can_bus/candump_decoder.hpp"
#include "contracts/dbc/dbc_parser.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

struct DecodeOptions {
  std::string dbc_path;
  std::string log_path;
  double default_timeout_s = 0.1;
};

int decode(const DecodeOptions& options) {
  hitch::can_bus::CanDatabase database;
  std::string error;
  if (!hitch::can_bus::load_dbc_file(options.dbc_path, database, error)) {
    fmt::print(stderr, "hitch can decode: {}\n", error);
    return 1;
  }
  hitch::can::CandumpReader reader;
  if (!reader.open(options.log_path, error)) {
    fmt::print(stderr, "hitch can decode: {}\n", error);
    return 1;
  }
  const auto timeout_ns = static_cast<std::int64_t>(options.default_timeout_s * 1e9);
  const hitch::can_bus::CandumpDecodeSummary summary =
      hitch::can_bus::decode_candump_log(reader, database, timeout_ns, std::cout, std::cerr);
  std::cout.flush();
  hitch::can_bus::print_summary(summary, std::cerr);
  return summary.read_error ? 1 : 0;
}

const bool registered = hitch::cli::register_command(
    "can", "CAN tools: decode candump logs with the vehicle's DBC", [](CLI::App& can) {
      can.require_subcommand(1);
      CLI::App* sub = can.add_subcommand("decode", "Print the decoded signals of a candump -L log as JSON lines");
      auto options = std::make_shared<DecodeOptions>();
      sub->add_option("--dbc", options->dbc_path, "CAN database, e.g. schemas/hitch.dbc")->required();
      sub->add_option("LOG", options->log_path, "candump -L / -l log file")->required();
      sub->add_option("--default-timeout-s", options->default_timeout_s,
                      "Timeout of messages without HitchTimeoutMs or GenMsgCycleTime in the DBC")
          ->check(CLI::PositiveNumber);
      sub->callback([options] { hitch::cli::set_exit_code(decode(*options)); });
    });

}  // namespace
