#pragma once

// Random generation of one type-valid operation node over earlier nodes: pads the warm
// start to the maximum graph size, and is the building block of node mutation.

#include <optional>
#include <span>

#include "metapg/core/rng.h"
#include "metapg/graph/graph.h"

namespace metapg {

struct RandomNodeOptions {
  // When set, the node must produce exactly this type (it replaces a node with consumers).
  std::optional<ValueType> required_type;
  int max_attempts = 1000;
};

// Draws an op uniformly from the catalogue's operations and operands uniformly from the
// earlier nodes whose type fits each slot, until the op's type rule accepts them.
// `earlier_types` are the types of the nodes the new node may read (none of them an output).
// Returns nullopt if no valid node was found within the attempts.
std::optional<Node> RandomOpNode(std::span<const ValueType> earlier_types, Rng& rng,
                                 const RandomNodeOptions& options = {});

}  // namespace metapg
