#include "framework/runtime/registry.hpp"

namespace hitch::rt {

bool ComponentRegistry::add(const std::string& type_name, Factory factory) {
  return factories_.emplace(type_name, std::move(factory)).second;
}

std::unique_ptr<Component> ComponentRegistry::create(const std::string& type_name) const {
  const auto found = factories_.find(type_name);
  return found == factories_.end() ? nullptr : found->second();
}

std::vector<std::string> ComponentRegistry::type_names() const {
  std::vector<std::string> names;
  for (const auto& [name, factory] : factories_) names.push_back(name);
  return names;
}

}  // namespace hitch::rt
