#pragma once
// Reading and writing the campaign's own files. Writes go to a temporary file beside the target
// and are renamed over it, so a reader (`hitch campaign status`, a merge, a second signal while
// exiting) sees the old file or the new one, never half of one.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace hitch::hil::campaign {

bool write_file_atomically(const std::string& path, const std::string& text);

struct JsonFile {
  std::optional<nlohmann::json> json;
  std::string error;  // "PATH: not found", "PATH: not complete JSON (...)", ...
};
JsonFile read_json_file(const std::string& path);

// The schema a campaign or shard file names, checked against the one this hitch writes:
// "" when it is that schema, else why not ("newer than this hitch reads", "not a ... file").
std::string schema_problem(const nlohmann::json& document, const std::string& expected);

std::string host_name();

}  // namespace hitch::hil::campaign
