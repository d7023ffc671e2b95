// DOT output of the phrasal network.
#include "author/network_dot.hpp"

#include "core/text.hpp"

namespace swh::author {

std::string network_dot(const Network& network) {
  std::string dot =
      "digraph network {\n"
      "  rankdir=LR;\n"
      "  node [shape=circle, width=0.25, fixedsize=true, label=\"\"];\n"
      "  edge [fontname=\"Helvetica\", fontsize=12];\n";
  dot +=
      "  s" + std::to_string(network.start) + " [shape=circle, style=filled, fillcolor=black];\n";
  dot += "  s" + std::to_string(network.final) + " [shape=doublecircle];\n";
  for (const Edge& edge : network.edges) {
    dot += "  s" + std::to_string(edge.from) + " -> s" + std::to_string(edge.to);
    if (edge.empty()) {
      dot += " [style=dashed, label=\"ε\", tooltip=\"" +
             escape_markup(network.condition_text(edge)) + "\"];\n";
      continue;
    }
    std::string functions;
    for (const std::string& f : edge.functions) functions += (functions.empty() ? "" : ", ") + f;
    dot += " [label=<" + escape_markup(edge.text());
    if (!functions.empty()) {
      dot += "<BR/><FONT POINT-SIZE=\"9\" COLOR=\"gray30\">" + escape_markup(functions) + "</FONT>";
    }
    dot +=
        ">, tooltip=\"" + edge.id + ": " + escape_markup(network.condition_text(edge)) + "\"];\n";
  }
  return dot + "}\n";
}

}  // namespace swh::author
