#include "hil/campaign/campaign_shard.hpp"

#include <charconv>

namespace hitch::hil::campaign {
namespace {

std::optional<int> whole_number(const std::string& text) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

}  // namespace

std::string Shard::to_string() const { return std::to_string(index) + "/" + std::to_string(count); }

std::optional<Shard> parse_shard(const std::string& text, std::string& error) {
  const auto slash = text.find('/');
  const auto k = slash == std::string::npos ? std::nullopt : whole_number(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : whole_number(text.substr(slash + 1));
  if (!k || !n) {
    error = "--shard " + text + ": expected K/N, two whole numbers (shard K of N, counted from 0)";
    return std::nullopt;
  }
  if (*n < 1) {
    error = "--shard " + text + ": N must be at least 1";
    return std::nullopt;
  }
  if (*k < 0 || *k >= *n) {
    error = "--shard " + text + ": K must be in 0.." + std::to_string(*n - 1) + " (shards are counted from 0)";
    return std::nullopt;
  }
  return Shard{*k, *n};
}

}  // namespace hitch::hil::campaign
