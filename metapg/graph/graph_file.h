#pragma once

// The graph file format, versioned JSON:
//   {"format": "metapg-graph", "version": 1,
//    "nodes": [{"id": 0, "op": "pi"}, ..., {"id": 10, "op": "action_dist", "inputs": [0, 5]},
//              ..., {"id": 35, "op": "critic_loss", "inputs": [34]}]}
// Node ids must equal their position. Loading validates the graph; every error is one line
// naming the source, the node or field, and what was expected.

#include <string>
#include <string_view>

#include "metapg/graph/graph.h"

namespace metapg {

inline constexpr std::string_view kGraphFormatName = "metapg-graph";
inline constexpr int kGraphFormatVersion = 1;

std::string GraphToJson(const Graph& graph);
// `source` names where the text came from, for error messages.
Graph GraphFromJson(std::string_view text, std::string_view source);

Graph LoadGraphFile(const std::string& path);
void SaveGraphFile(const Graph& graph, const std::string& path);

}  // namespace metapg
