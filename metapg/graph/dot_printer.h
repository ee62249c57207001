#pragma once

// Graphviz DOT for a graph: inputs as boxes, operations as ellipses, outputs as double
// octagons, operand slots labelled where order matters. Render with `dot -Tsvg`.

#include <string>

#include "metapg/graph/graph.h"

namespace metapg {

struct DotOptions {
  bool include_dead_nodes = false;  // padding and other nodes that reach no output, greyed
};

std::string PrintDot(const Graph& graph, const DotOptions& options = {});

}  // namespace metapg
