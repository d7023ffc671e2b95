// The phrasal network as a Graphviz DOT picture, like Figure 4 of the paper: states as small
// circles, each edge labelled with its words and, in a smaller font, its functions; empty
// edges dashed.
#pragma once

#include <string>

#include "author/network.hpp"

namespace swh::author {

std::string network_dot(const Network& network);

}  // namespace swh::author
