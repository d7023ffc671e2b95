#include "author/grammar_json.hpp"

#include <nlohmann/json.hpp>

namespace swh::author {

void to_json(nlohmann::json& json, const Diagnostic& diagnostic) {
  json = {{"severity", diagnostic.severity == Diagnostic::Severity::error ? "error" : "warning"},
          {"line", diagnostic.where.line.value_or(0)},
          {"column", diagnostic.where.column.value_or(0)},
          {"message", diagnostic.message},
          {"hint", diagnostic.hint}};
}

nlohmann::json edge_json(const Network& network, const Edge& edge) {
  return {{"id", edge.id},
          {"from", edge.from},
          {"to", edge.to},
          {"text", edge.text()},
          {"words", edge.words},
          {"content_key", edge.content_key},
          {"functions", edge.functions},
          {"condition", network.condition_text(edge)}};
}

nlohmann::json failure_json(const Network& network, const Context& context, int condition) {
  const NetworkCondition& c = network.conditions[static_cast<std::size_t>(condition)];
  nlohmann::json features = nlohmann::json::object();
  for (const std::string& name : c.condition.features()) features[name] = context.describe(name);
  return {{"condition", c.text}, {"line", c.line}, {"features", features}};
}

nlohmann::json path_json(const Network& network, const Path& path) {
  nlohmann::json edges = nlohmann::json::array();
  for (int e : path) {
    const Edge& edge = network.edges[static_cast<std::size_t>(e)];
    if (!edge.empty()) edges.push_back(edge.id);
  }
  return {{"text", path_text(network, path)}, {"edges", edges}};
}

}  // namespace swh::author
