#pragma once
// Reading summary.json and campaign.json defensively: a missing key or a value of another type
// gives the fallback, never an exception or an assertion (a run's summary may be partial).
// find() rather than json::value(), which GCC 12's -Wnull-dereference flags when inlined.
#include <nlohmann/json.hpp>

#include <initializer_list>
#include <optional>
#include <string>

namespace hitch::hil::campaign {

inline const nlohmann::json* json_at(const nlohmann::json& j, std::initializer_list<const char*> keys) {
  const nlohmann::json* node = &j;
  for (const char* key : keys) {
    if (!node->is_object()) return nullptr;
    const auto it = node->find(key);
    if (it == node->end()) return nullptr;
    node = &*it;
  }
  return node;
}

inline std::optional<double> number_at(const nlohmann::json& j, std::initializer_list<const char*> keys) {
  const nlohmann::json* node = json_at(j, keys);
  if (node == nullptr || !node->is_number()) return std::nullopt;
  return node->get<double>();
}

inline std::string string_at(const nlohmann::json& j, std::initializer_list<const char*> keys, std::string fallback) {
  const nlohmann::json* node = json_at(j, keys);
  return node != nullptr && node->is_string() ? node->get<std::string>() : fallback;
}

inline bool flag_at(const nlohmann::json& j, std::initializer_list<const char*> keys) {
  const nlohmann::json* node = json_at(j, keys);
  return node != nullptr && node->is_boolean() && node->get<bool>();
}

}  // namespace hitch::hil::campaign
