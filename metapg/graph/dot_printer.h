#pragma once

// Graphviz DOT for a graph: inputs as boxes, operations as ellipses, outputs as double
// octagons, operand slots labelled where order matters. Render with `dot -Tsvg`.

#include <string>
#include <vector>

#include "metapg/graph/graph.h"

namespace metapg {

struct DotOptions {
  bool include_dead_nodes = false;  // padding and other nodes that reach no output, greyed
  // per node, when not empty: drawn filled (the report marks what differs from the warm start)
  std::vector<bool> highlighted;
};

std::string PrintDot(const Graph& graph, const DotOptions& options = {});

}  // namespace metapg
