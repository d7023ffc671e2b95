// An application context: the JSON object of features against which a grammar's IF: conditions
// are evaluated ("type(cxt) = action-error"). See ../shared/docs/grammar.md, "Context files".
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace swh::author {

class Context {
 public:
  // Parses a JSON object; `source` names it in errors (a file path, "--context").
  // Throws swh::Error (parse_error) with line and column when the text is not a JSON object.
  static Context parse(std::string_view json_text, std::string_view source = {});
  static Context from_json(nlohmann::json object, std::string_view source = {});

  bool has(std::string_view feature) const;
  // `name(cxt)` alone: the feature is present and truthy (true, a non-empty string, a
  // non-zero number).
  bool truthy(std::string_view feature) const;
  // `name(cxt) = literal`: false when the feature is missing. Strings compare exactly, numbers
  // numerically (1 = 1.0), booleans with the literals true and false.
  bool equals(std::string_view feature, std::string_view literal) const;

  // `a(cxt) = b(cxt)`: both present and equal (numbers numerically, 1 = 1.0).
  bool same(std::string_view feature_a, std::string_view feature_b) const;
  // The feature's value as JSON text for messages ("\"late\"", "3"), or "missing".
  std::string describe(std::string_view feature) const;

  const nlohmann::json& features() const { return features_; }

 private:
  explicit Context(nlohmann::json features) : features_(std::move(features)) {}
  const nlohmann::json* find(std::string_view feature) const;

  nlohmann::json features_;
};

// Reads one context (a JSON object), several (a JSON array of objects, or JSON Lines: one
// object per line) from a file. Throws swh::Error naming the file, line and column.
std::vector<Context> load_contexts(const std::string& path);
std::vector<Context> parse_contexts(std::string_view text, std::string_view source);

}  // namespace swh::author
