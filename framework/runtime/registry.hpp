#pragma once
// Component factories by type name, so a deployment file can name the components it needs.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/runtime/component.hpp"

namespace hitch::rt {

class ComponentRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Component>()>;

  // Returns false (and changes nothing) when type_name is already registered.
  bool add(const std::string& type_name, Factory factory);
  template <typename C>
  bool add(const std::string& type_name) {
    return add(type_name, [] { return std::make_unique<C>(); });
  }
  std::unique_ptr<Component> create(const std::string& type_name) const;  // nullptr if unknown
  bool contains(const std::string& type_name) const { return factories_.count(type_name) > 0; }
  std::vector<std::string> type_names() const;

 private:
  std::map<std::string, Factory> factories_;
};

}  // namespace hitch::rt
