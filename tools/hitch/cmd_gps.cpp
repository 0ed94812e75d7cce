// `hitch gps decode FILE`: one JSON line per accepted NMEA sentence on stdout, the count of
// rejected lines by reason on stderr. Exit status 1 when FILE cannot be read.
#include <fmt/core.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "components/gps/nmea_log_decoder.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

int decode_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    fmt::print(stderr, "hitch gps decode: cannot open {}\n", path);
    return 1;
  }
  const hitch::gps::NmeaLogSummary summary = hitch::gps::decode_nmea_log(in, std::cout);
  std::cout.flush();
  if (in.bad()) {
    fmt::print(stderr, "hitch gps decode: read error in {}\n", path);
    return 1;
  }
  hitch::gps::print_summary(summary, std::cerr);
  return 0;
}

const bool registered = hitch::cli::register_command(
    "gps", "NMEA 0183 tools for the RTK receivers", [](CLI::App& gps) {
      gps.require_subcommand(1);
      CLI::App* decode = gps.add_subcommand("decode", "Print each accepted sentence of an NMEA log as a JSON line");
      auto path = std::make_shared<std::string>();
      decode->add_option("FILE", *path, "NMEA log, one sentence a line")->required();
      decode->callback([path] { hitch::cli::set_exit_code(decode_file(*path)); });
    });

}  // namespace
