// The grammar's diagnostics, its network's edges and the paths generated through it, as JSON:
// what `swh grammar check | network | generate --json` print.
//
//   nlohmann::json j = check_grammar(text, path).diagnostics;   // Diagnostic, by ADL
//   nlohmann::json p = path_json(network, lattice.sample(rng));  // {text, edges[]}
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "author/context.hpp"
#include "author/generator.hpp"
#include "author/grammar.hpp"
#include "author/network.hpp"

namespace swh::author {

void to_json(nlohmann::json& json, const Diagnostic& diagnostic);

// {id, from, to, text, words, content_key, functions, condition}
nlohmann::json edge_json(const Network& network, const Edge& edge);
// The condition `condition` (an index into network.conditions) that failed in `context`, with
// the values it read there.
nlohmann::json failure_json(const Network& network, const Context& context, int condition);
// {text, edges[]}: the path's words and its edges' ids (empty edges left out).
nlohmann::json path_json(const Network& network, const Path& path);

}  // namespace swh::author
