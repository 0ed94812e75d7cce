#pragma once
// What makes two shards parts of one campaign: the spec's bytes, the base scenario's bytes and
// every drawn run (index, seed, scenario text), each as a SHA-256. Equal draws_sha256 means every
// run is the same wherever it runs; the spec and base hashes catch an edit that changed no draw
// (a comment) but is still another spec.
#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

#include "hil/campaign/campaign_spec.hpp"
#include "hil/campaign/scenario_draw.hpp"

namespace hitch::hil::campaign {

// Lower-case hex SHA-256 of bytes.
std::string sha256_hex(std::string_view bytes);

// {spec_sha256, base_sha256, draws_sha256}; a file that cannot be read hashes as empty.
nlohmann::json campaign_identity(const CampaignSpec& spec, const std::vector<DrawnRun>& runs);

}  // namespace hitch::hil::campaign
