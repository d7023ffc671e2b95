// Fuzzes the grammar reader and, for every grammar it accepts, the network compiler, the counts
// and the script writer: no input may crash them, and an accepted grammar must compile to a
// network whose every phrase the script records.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "author/grammar.hpp"
#include "author/network.hpp"
#include "author/path_count.hpp"
#include "author/script.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;  // keep each run short; the reader is line-oriented anyway
  std::string_view text(reinterpret_cast<const char*>(data), size);
  swh::author::GrammarCheck check = swh::author::check_grammar(text, "fuzz.grammar");
  for (const swh::author::Diagnostic& d : check.diagnostics) {
    if (!d.where.line || *d.where.line < 1 || !d.where.column || *d.where.column < 1) std::abort();
  }
  if (!check.ok()) return 0;
  try {
    swh::author::Network network = swh::author::compile_network(*check.grammar);
    if (network.edges.size() > 2000) return 0;
    swh::author::NetworkCounts counts = swh::author::count_network(network);
    if (counts.utterances.is_zero()) std::abort();  // a well-formed grammar says something
    swh::author::Script script = swh::author::write_script(network);
    for (std::size_t e = 0; e < network.edges.size(); ++e) {
      if (!network.edges[e].empty() && script.recordings[e] < 1) std::abort();
    }
  } catch (const swh::Error&) {
  }
  return 0;
}
