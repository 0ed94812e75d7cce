#include "framework/config/schema_validator.hpp"

#include <gtest/gtest.h>

namespace hitch::config {
namespace {

const char* kSchema = R"({
  "type": "object",
  "additionalProperties": false,
  "required": ["name", "groups"],
  "properties": {
    "name": {"type": "string"},
    "rate_hz": {"type": "number", "exclusiveMinimum": 0, "maximum": 1000, "default": 100},
    "mode": {"enum": ["simulated", "monotonic"], "default": "simulated"},
    "flag": {"type": "boolean"},
    "groups": {"type": "array", "minItems": 1, "items": {"$ref": "#/definitions/group"}}
  },
  "definitions": {
    "group": {
      "type": "object",
      "additionalProperties": false,
      "required": ["divisor"],
      "properties": {
        "divisor": {"type": "integer", "minimum": 1},
        "offset": {"type": "integer", "minimum": 0, "default": 0}
      }
    }
  }
})";

std::vector<ValidationError> validate(const std::string& text, YAML::Node* out = nullptr) {
  const SchemaValidator validator(YAML::Load(kSchema));
  LoadedDocument loaded = load_and_validate_string(text, "doc.yaml", validator);
  if (out != nullptr) *out = loaded.document;
  return loaded.errors;
}

TEST(SchemaValidatorTest, AcceptsValidDocumentAndFillsDefaults) {
  YAML::Node document;
  const auto errors = validate("name: a\ngroups:\n  - divisor: 2\n", &document);
  ASSERT_TRUE(errors.empty()) << join_errors(errors);
  EXPECT_EQ(document["rate_hz"].as<double>(), 100.0);
  EXPECT_EQ(document["mode"].as<std::string>(), "simulated");
  EXPECT_EQ(document["groups"][0]["offset"].as<int>(), 0);
}

TEST(SchemaValidatorTest, RejectsUnknownKeyWithFileLineAndPath) {
  const auto errors = validate("name: a\ngroups:\n  - divisor: 2\n    ofset: 1\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].to_string(), "doc.yaml:4: groups[0].ofset: unknown key (allowed: divisor, offset)");
}

TEST(SchemaValidatorTest, RejectsTypeErrorWithLine) {
  const auto errors = validate("name: a\nrate_hz: fast\ngroups:\n  - divisor: 2\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].line, 2);
  EXPECT_EQ(errors[0].key, "rate_hz");
  EXPECT_EQ(errors[0].message, "expected number, got 'fast'");
}

TEST(SchemaValidatorTest, IntegerRefusesFractionAndQuotedNumber) {
  const auto fraction = validate("name: a\ngroups:\n  - divisor: 2.5\n");
  ASSERT_EQ(fraction.size(), 1u);
  EXPECT_EQ(fraction[0].key, "groups[0].divisor");
  const auto quoted = validate("name: a\ngroups:\n  - divisor: \"2\"\n");
  ASSERT_EQ(quoted.size(), 1u);
  EXPECT_EQ(quoted[0].message, "expected integer, got '2'");
}

TEST(SchemaValidatorTest, ReportsMissingRequiredKey) {
  const auto errors = validate("groups:\n  - divisor: 1\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "name");
  EXPECT_EQ(errors[0].message, "required key is missing");
}

TEST(SchemaValidatorTest, EnforcesBoundsEnumAndMinItems) {
  const auto errors = validate("name: a\nrate_hz: 0\nmode: wall\ngroups: []\n");
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].to_string(), "doc.yaml:2: rate_hz: must be > 0");
  EXPECT_EQ(errors[1].to_string(), "doc.yaml:3: mode: 'wall' is not one of: simulated, monotonic");
  EXPECT_EQ(errors[2].to_string(), "doc.yaml:4: groups: needs at least 1 item(s)");
}

TEST(SchemaValidatorTest, BooleanIsOnlyTrueOrFalse) {
  EXPECT_TRUE(validate("name: a\nflag: true\ngroups:\n  - divisor: 1\n").empty());
  const auto errors = validate("name: a\nflag: yes\ngroups:\n  - divisor: 1\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "flag");
}

TEST(SchemaValidatorTest, ReportsDuplicateKey) {
  const auto errors = validate("name: a\nname: b\ngroups:\n  - divisor: 1\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].to_string(), "doc.yaml:2: name: duplicate key");
}

TEST(SchemaValidatorTest, ReportsYamlSyntaxErrorWithLine) {
  const auto errors = validate("name: a\ngroups: [\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_GT(errors[0].line, 0);
  EXPECT_NE(errors[0].message.find("YAML syntax"), std::string::npos);
}

TEST(SchemaValidatorTest, ReportsUnresolvableRef) {
  const SchemaValidator validator(YAML::Load(R"({"$ref": "#/definitions/missing"})"));
  const auto errors = validator.validate(YAML::Load("a: 1"), "doc.yaml");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].message, "schema error: unresolvable $ref '#/definitions/missing'");
}

TEST(SchemaValidatorTest, MissingFileIsAnError) {
  const SchemaValidator validator(YAML::Load(kSchema));
  const auto loaded = load_and_validate("/nonexistent/deployment.yaml", validator);
  ASSERT_EQ(loaded.errors.size(), 1u);
  EXPECT_EQ(loaded.errors[0].message, "cannot open file");
}

}  // namespace
}  // namespace hitch::config
