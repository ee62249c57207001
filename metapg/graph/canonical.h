#pragma once

// A canonical form of a graph, so that graphs differing only in form compute bit for bit
// the same thing: pruned to what reaches an output, operands of commutative ops sorted,
// common subexpressions merged, and op nodes placed in a canonical topological order.
// The interpreter always runs the canonical form; the functional hash rests on it.

#include <cstdint>
#include <vector>

#include "metapg/graph/graph.h"

namespace metapg {

// Per node: a hash of the expression it computes, invariant to node order and to the order
// of commutative operands. Equal expressions have equal hashes.
std::vector<uint64_t> StructuralHashes(const Graph& graph);

// The canonical form of a valid graph (see above). Inputs keep their indices, the outputs
// stay last; an optional input no output reads is dropped, as a dead node is.
Graph Canonicalize(const Graph& graph);

}  // namespace metapg
