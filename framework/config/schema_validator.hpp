#pragma once
// Validates a YAML document against a JSON Schema subset: type, properties, required,
// additionalProperties (false or a schema), enum, minimum, maximum, exclusiveMinimum, items,
// minItems, $ref to "#/definitions/..." or "#/$defs/...", and default (filled into the
// document where a property is absent). Errors carry the document's file and line so a user
// can find the offending key: "deployment.yaml:12: components[1].budget_ms: must be >= 0".
// Schemas may be written in JSON or YAML (JSON is YAML), and are read with yaml-cpp too.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace hitch::config {

struct ValidationError {
  std::string file;
  int line = 0;         // 1-based; 0 when the document has no position for it
  std::string key;      // path from the root, e.g. "components[1].budget_ms"; "" for the root
  std::string message;

  std::string to_string() const;  // "file:line: key: message"
};

class SchemaValidator {
 public:
  // schema is the parsed schema document (its root holds "definitions" for $ref).
  explicit SchemaValidator(YAML::Node schema);
  static SchemaValidator from_file(const std::string& schema_path);  // throws YAML::Exception

  // Checks document and writes defaults into it. Returns every error found (empty = valid).
  std::vector<ValidationError> validate(YAML::Node document, const std::string& file) const;

 private:
  void check(const YAML::Node& schema, YAML::Node value, const std::string& key,
             const std::string& file, std::vector<ValidationError>& errors, int depth) const;
  YAML::Node resolve(const YAML::Node& schema, const std::string& key, const std::string& file,
                     std::vector<ValidationError>& errors) const;

  YAML::Node root_;
};

// Loads a YAML file and validates it; errors include YAML syntax errors with their line.
struct LoadedDocument {
  YAML::Node document;
  std::vector<ValidationError> errors;
  bool ok() const { return errors.empty(); }
};
LoadedDocument load_and_validate(const std::string& document_path, const SchemaValidator& validator);
LoadedDocument load_and_validate_string(const std::string& text, const std::string& file_name,
                                        const SchemaValidator& validator);

std::string join_errors(const std::vector<ValidationError>& errors);  // one per line

}  // namespace hitch::config
