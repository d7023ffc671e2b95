// Feature lookup and literal comparison for application contexts.
#include "author/context.hpp"

#include <algorithm>
#include <charconv>

#include "core/file.hpp"
#include "core/text.hpp"
#include "swh/error.hpp"

namespace swh::author {
namespace {

std::optional<double> as_number(std::string_view literal) {
  double value = 0;
  auto [end, ec] = std::from_chars(literal.data(), literal.data() + literal.size(), value);
  if (ec != std::errc() || end != literal.data() + literal.size()) return std::nullopt;
  return value;
}

}  // namespace

Context Context::parse(std::string_view json_text, std::string_view source) {
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports the byte just past the offending one.
    std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    throw Error(Errc::parse_error, "the context is not valid JSON",
                position_in_text(json_text, offset, source),
                "write a JSON object of features, e.g. {\"type\": \"action-error\"}");
  }
  return from_json(std::move(value), source);
}

Context Context::from_json(nlohmann::json object, std::string_view source) {
  if (!object.is_object()) {
    ErrorPosition where;
    where.source = std::string(source);
    throw Error(Errc::parse_error,
                std::string("the context is a JSON ") + object.type_name() + ", not an object",
                where, "write a JSON object of features, e.g. {\"type\": \"action-error\"}");
  }
  return Context(std::move(object));
}

const nlohmann::json* Context::find(std::string_view feature) const {
  auto it = features_.find(std::string(feature));
  return it == features_.end() ? nullptr : &*it;
}

bool Context::has(std::string_view feature) const {
  return find(feature) != nullptr;
}

bool Context::truthy(std::string_view feature) const {
  const nlohmann::json* value = find(feature);
  if (value == nullptr) return false;
  if (value->is_boolean()) return value->get<bool>();
  if (value->is_string()) return !value->get_ref<const std::string&>().empty();
  if (value->is_number()) return value->get<double>() != 0.0;
  if (value->is_array() || value->is_object()) return !value->empty();
  return false;  // null
}

bool Context::equals(std::string_view feature, std::string_view literal) const {
  const nlohmann::json* value = find(feature);
  if (value == nullptr) return false;
  if (value->is_string()) return value->get_ref<const std::string&>() == literal;
  if (value->is_boolean()) return literal == (value->get<bool>() ? "true" : "false");
  if (value->is_number()) {
    std::optional<double> number = as_number(literal);
    return number && *number == value->get<double>();
  }
  return false;
}

bool Context::same(std::string_view feature_a, std::string_view feature_b) const {
  const nlohmann::json* a = find(feature_a);
  const nlohmann::json* b = find(feature_b);
  if (a == nullptr || b == nullptr) return false;
  if (a->is_number() && b->is_number()) return a->get<double>() == b->get<double>();
  return *a == *b;
}

std::string Context::describe(std::string_view feature) const {
  const nlohmann::json* value = find(feature);
  return value == nullptr ? "missing" : value->dump();
}

std::vector<Context> parse_contexts(std::string_view text, std::string_view source) {
  std::vector<Context> contexts;
  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) {
    // Not one JSON document: JSON Lines, one object per non-blank line.
    std::size_t line_start = 0;
    while (line_start < text.size()) {
      std::size_t end = std::min(text.find('\n', line_start), text.size());
      std::string_view line = text.substr(line_start, end - line_start);
      if (line.find_first_not_of(" \t\r") != std::string_view::npos) {
        try {
          contexts.push_back(Context::parse(line, source));
        } catch (const Error& e) {
          // A single multi-line object with a syntax error is likelier than JSON Lines with a
          // bad first line: report the whole document's error then.
          if (contexts.empty()) Context::parse(text, source);
          ErrorPosition where =
              position_in_text(text, line_start + e.where().byte_offset.value_or(0), source);
          throw Error(e.code(), e.message(), where, e.hint());
        }
      }
      line_start = end + 1;
    }
    if (contexts.empty()) contexts.push_back(Context::parse(text, source));  // reports the error
    return contexts;
  }
  if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      try {
        contexts.push_back(Context::from_json(value[i], source));
      } catch (const Error& e) {
        ErrorPosition where;
        where.source = std::string(source);
        throw Error(e.code(), "context " + std::to_string(i + 1) + " of the array: " + e.message(),
                    where, e.hint());
      }
    }
    return contexts;
  }
  contexts.push_back(Context::from_json(std::move(value), source));
  return contexts;
}

std::vector<Context> load_contexts(const std::string& path) {
  return parse_contexts(read_file(path), path);
}

}  // namespace swh::author
