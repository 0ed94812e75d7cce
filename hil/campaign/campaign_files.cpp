#include "hil/campaign/campaign_files.hpp"

#include <unistd.h>

#include <array>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hitch::hil::campaign {
namespace {

// "hitch.hil.campaign/1" -> {"hitch.hil.campaign", 1}
std::pair<std::string, int> split_schema(const std::string& schema) {
  const auto slash = schema.rfind('/');
  if (slash == std::string::npos) return {schema, -1};
  int version = -1;
  const char* begin = schema.data() + slash + 1;
  const char* end = schema.data() + schema.size();
  const auto [ptr, ec] = std::from_chars(begin, end, version);
  if (ec != std::errc() || ptr != end) version = -1;
  return {schema.substr(0, slash), version};
}

}  // namespace

bool write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) std::remove(temporary.c_str());
  return !ec;
}

JsonFile read_json_file(const std::string& path) {
  JsonFile file;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    file.error = path + ": not found";
    return file;
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    file.json = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    file.error = path + ": not complete JSON (truncated or damaged): " + e.what();
    return file;
  }
  if (!file.json->is_object()) {
    file.json.reset();
    file.error = path + ": not a JSON object";
  }
  return file;
}

std::string schema_problem(const nlohmann::json& document, const std::string& expected) {
  const auto it = document.find("schema");
  if (it == document.end() || !it->is_string()) return "has no schema (expected " + expected + ")";
  const std::string schema = it->get<std::string>();
  if (schema == expected) return "";
  const auto [name, version] = split_schema(schema);
  const auto [expected_name, expected_version] = split_schema(expected);
  if (name == expected_name && version > expected_version) {
    return "schema " + schema + " is newer than this hitch reads (" + expected + "): use the hitch that wrote it";
  }
  return "schema " + schema + " is not " + expected;
}

std::string host_name() {
  std::array<char, 256> name{};
  if (::gethostname(name.data(), name.size() - 1) != 0) return "unknown";
  return name.data();
}

}  // namespace hitch::hil::campaign
