// DOT output of the phrasal network.
#include "author/network_dot.hpp"

namespace swh::author {
namespace {

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string network_dot(const Network& network) {
  std::string dot = "digraph network {\n"
                    "  rankdir=LR;\n"
                    "  node [shape=circle, width=0.25, fixedsize=true, label=\"\"];\n"
                    "  edge [fontname=\"Helvetica\", fontsize=12];\n";
  dot += "  s" + std::to_string(network.start) + " [shape=circle, style=filled, fillcolor=black];\n";
  dot += "  s" + std::to_string(network.final) + " [shape=doublecircle];\n";
  for (const Edge& edge : network.edges) {
    dot += "  s" + std::to_string(edge.from) + " -> s" + std::to_string(edge.to);
    if (edge.empty()) {
      dot += " [style=dashed, label=\"ε\", tooltip=\"" + html_escape(network.condition_text(edge)) + "\"];\n";
      continue;
    }
    std::string functions;
    for (const std::string& f : edge.functions) functions += (functions.empty() ? "" : ", ") + f;
    dot += " [label=<" + html_escape(edge.text());
    if (!functions.empty()) {
      dot += "<BR/><FONT POINT-SIZE=\"9\" COLOR=\"gray30\">" + html_escape(functions) + "</FONT>";
    }
    dot += ">, tooltip=\"" + edge.id + ": " + html_escape(network.condition_text(edge)) + "\"];\n";
  }
  return dot + "}\n";
}

}  // namespace swh::author
