#pragma once

// Drawing a loss graph for the report: the live subgraph as DOT (metapg/graph/dot_printer.h),
// laid out and rendered to SVG by Graphviz in-process (libgvc), with the nodes that compute
// something the warm start does not filled.

#include <string>
#include <vector>

#include "metapg/graph/graph.h"

namespace metapg {

// Per node of `graph`: whether it computes an expression that no node of `reference` computes
// (StructuralHashes, so node order and commutative operand order do not count). Inputs and
// outputs are never marked; an output whose expression changed shows through its operands.
std::vector<bool> NodesNotIn(const Graph& graph, const Graph& reference);

// The SVG element (no XML prolog, ready to inline in HTML) of Graphviz's `dot` layout of a
// DOT text. A text Graphviz cannot read or lay out is an InternalError (metapg writes it).
std::string RenderDotSvg(const std::string& dot);

// RenderDotSvg of the live subgraph of `graph`, NodesNotIn(graph, reference) highlighted.
std::string DrawGraphSvg(const Graph& graph, const Graph& reference);

}  // namespace metapg
