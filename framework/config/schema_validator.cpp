#include "framework/config/schema_validator.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace hitch::config {
namespace {

constexpr int kMaxDepth = 64;  // bounds $ref recursion in a faulty schema

int line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? 0 : mark.line + 1;
}

// yaml-cpp's missing keys are "zombie" nodes whose type queries throw; this returns a valid,
// undefined node instead, so every keyword lookup below is safe.
YAML::Node get(const YAML::Node& node, const std::string& key) {
  if (!node.IsDefined() || !node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node child = node[key];
  return child.IsDefined() ? child : YAML::Node(YAML::NodeType::Undefined);
}

bool is_plain(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

bool parse_integer(const std::string& text, long long& out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtoll(text.c_str(), &end, 10);
  return errno == 0 && end == text.c_str() + text.size();
}

bool parse_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size() && std::isfinite(out);
}

bool has_type(const YAML::Node& value, const std::string& type) {
  long long integer = 0;
  double number = 0;
  if (type == "object") return value.IsMap();
  if (type == "array") return value.IsSequence();
  if (type == "string") return value.IsScalar();
  if (type == "null") return value.IsNull();
  if (type == "integer") return is_plain(value) && parse_integer(value.Scalar(), integer);
  if (type == "number") return is_plain(value) && parse_number(value.Scalar(), number);
  if (type == "boolean") return is_plain(value) && (value.Scalar() == "true" || value.Scalar() == "false");
  return false;
}

std::string child_key(const std::string& parent, const std::string& name) {
  return parent.empty() ? name : parent + "." + name;
}

std::string describe(const YAML::Node& value) {
  if (value.IsMap()) return "an object";
  if (value.IsSequence()) return "an array";
  if (value.IsNull()) return "null";
  return "'" + value.Scalar() + "'";
}

}  // namespace

std::string ValidationError::to_string() const {
  std::ostringstream out;
  out << file << ':' << line << ": " << (key.empty() ? "(document)" : key) << ": " << message;
  return out.str();
}

std::string join_errors(const std::vector<ValidationError>& errors) {
  std::string text;
  for (const auto& error : errors) text += error.to_string() + "\n";
  return text;
}

SchemaValidator::SchemaValidator(YAML::Node schema) : root_(std::move(schema)) {}

SchemaValidator SchemaValidator::from_file(const std::string& schema_path) {
  return SchemaValidator(YAML::LoadFile(schema_path));
}

std::vector<ValidationError> SchemaValidator::validate(YAML::Node document, const std::string& file) const {
  std::vector<ValidationError> errors;
  check(root_, document, "", file, errors, 0);
  return errors;
}

YAML::Node SchemaValidator::resolve(const YAML::Node& schema, const std::string& key, const std::string& file,
                                    std::vector<ValidationError>& errors) const {
  const YAML::Node ref = get(schema, "$ref");
  if (!ref.IsDefined()) return schema;
  const std::string target = ref.as<std::string>();
  for (const char* prefix : {"#/definitions/", "#/$defs/"}) {
    const std::string p(prefix);
    if (target.rfind(p, 0) == 0) {
      const YAML::Node definitions = get(root_, p.substr(2, p.size() - 3));
      const YAML::Node found = get(definitions, target.substr(p.size()));
      if (found.IsDefined() && found.IsMap()) return found;
    }
  }
  errors.push_back({file, 0, key, "schema error: unresolvable $ref '" + target + "'"});
  return YAML::Node(YAML::NodeType::Undefined);
}

void SchemaValidator::check(const YAML::Node& schema_in, YAML::Node value, const std::string& key,
                            const std::string& file, std::vector<ValidationError>& errors, int depth) const {
  if (depth > kMaxDepth) {
    errors.push_back({file, line_of(value), key, "schema error: $ref nesting deeper than 64"});
    return;
  }
  const YAML::Node schema = resolve(schema_in, key, file, errors);
  if (!schema.IsMap()) return;
  if (get(schema, "$ref").IsDefined()) {
    check(schema, value, key, file, errors, depth + 1);
    return;
  }
  const int line = line_of(value);

  if (const YAML::Node type = get(schema, "type"); type.IsDefined()) {
    std::vector<std::string> allowed;
    if (type.IsSequence()) {
      for (const auto& t : type) allowed.push_back(t.as<std::string>());
    } else {
      allowed.push_back(type.as<std::string>());
    }
    bool matches = false;
    for (const auto& t : allowed) matches = matches || has_type(value, t);
    if (!matches) {
      std::string expected;
      for (const auto& t : allowed) expected += (expected.empty() ? "" : " or ") + t;
      errors.push_back({file, line, key, "expected " + expected + ", got " + describe(value)});
      return;  // the remaining keywords assume the right type
    }
  }

  if (const YAML::Node options = get(schema, "enum"); options.IsSequence()) {
    bool found = false;
    std::string listed;
    for (const auto& option : options) {
      listed += (listed.empty() ? "" : ", ") + option.as<std::string>();
      found = found || (value.IsScalar() && value.Scalar() == option.as<std::string>());
    }
    if (!found) errors.push_back({file, line, key, describe(value) + " is not one of: " + listed});
  }

  double number = 0;
  if (is_plain(value) && parse_number(value.Scalar(), number)) {
    if (const YAML::Node minimum = get(schema, "minimum"); minimum.IsDefined() && number < minimum.as<double>()) {
      errors.push_back({file, line, key, "must be >= " + minimum.as<std::string>()});
    }
    if (const YAML::Node minimum = get(schema, "exclusiveMinimum"); minimum.IsDefined() && number <= minimum.as<double>()) {
      errors.push_back({file, line, key, "must be > " + minimum.as<std::string>()});
    }
    if (const YAML::Node maximum = get(schema, "maximum"); maximum.IsDefined() && number > maximum.as<double>()) {
      errors.push_back({file, line, key, "must be <= " + maximum.as<std::string>()});
    }
  }

  if (value.IsSequence()) {
    if (const YAML::Node min_items = get(schema, "minItems"); min_items.IsDefined() && value.size() < min_items.as<std::size_t>()) {
      errors.push_back({file, line, key, "needs at least " + min_items.as<std::string>() + " item(s)"});
    }
    if (const YAML::Node items = get(schema, "items"); items.IsMap()) {
      for (std::size_t i = 0; i < value.size(); ++i) {
        check(items, value[i], key + "[" + std::to_string(i) + "]", file, errors, depth + 1);
      }
    }
  }

  if (!value.IsMap()) return;
  const YAML::Node properties = get(schema, "properties");
  const YAML::Node additional = get(schema, "additionalProperties");
  const YAML::Node& const_value = value;
  std::set<std::string> seen;
  std::vector<std::pair<std::string, YAML::Node>> entries;
  for (const auto& entry : value) {
    const std::string name = entry.first.Scalar();
    if (!seen.insert(name).second) {
      errors.push_back({file, line_of(entry.first), child_key(key, name), "duplicate key"});
      continue;
    }
    entries.emplace_back(name, entry.first);
  }
  for (const auto& [name, key_node] : entries) {
    const YAML::Node property = get(properties, name);
    if (property.IsDefined()) {
      check(property, const_value[name], child_key(key, name), file, errors, depth + 1);
    } else if (additional.IsDefined() && additional.IsScalar() && additional.Scalar() == "false") {
      std::string allowed;
      if (properties.IsMap()) {
        for (const auto& p : properties) allowed += (allowed.empty() ? "" : ", ") + p.first.Scalar();
      }
      errors.push_back({file, line_of(key_node), child_key(key, name),
                        "unknown key" + (allowed.empty() ? std::string() : " (allowed: " + allowed + ")")});
    } else if (additional.IsMap()) {
      check(additional, const_value[name], child_key(key, name), file, errors, depth + 1);
    }
  }
  if (const YAML::Node required = get(schema, "required"); required.IsSequence()) {
    for (const auto& r : required) {
      const std::string name = r.as<std::string>();
      if (!seen.count(name)) errors.push_back({file, line, child_key(key, name), "required key is missing"});
    }
  }
  if (properties.IsMap()) {
    for (const auto& p : properties) {
      const std::string name = p.first.Scalar();
      if (seen.count(name)) continue;
      std::vector<ValidationError> ignored;
      const YAML::Node property = resolve(p.second, child_key(key, name), file, ignored);
      if (property.IsMap() && get(property, "default").IsDefined()) value[name] = YAML::Clone(get(property, "default"));
    }
  }
}

LoadedDocument load_and_validate_string(const std::string& text, const std::string& file_name,
                                        const SchemaValidator& validator) {
  LoadedDocument loaded;
  try {
    loaded.document = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    loaded.errors.push_back({file_name, e.mark.line < 0 ? 0 : e.mark.line + 1, "", "YAML syntax: " + e.msg});
    return loaded;
  }
  loaded.errors = validator.validate(loaded.document, file_name);
  return loaded;
}

LoadedDocument load_and_validate(const std::string& document_path, const SchemaValidator& validator) {
  LoadedDocument loaded;
  try {
    loaded.document = YAML::LoadFile(document_path);
  } catch (const YAML::BadFile&) {
    loaded.errors.push_back({document_path, 0, "", "cannot open file"});
    return loaded;
  } catch (const YAML::Exception& e) {
    loaded.errors.push_back({document_path, e.mark.line < 0 ? 0 : e.mark.line + 1, "", "YAML syntax: " + e.msg});
    return loaded;
  }
  loaded.errors = validator.validate(loaded.document, document_path);
  return loaded;
}

}  // namespace hitch::config
