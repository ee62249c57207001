#pragma once

// MetaPG's mutation (App. B, App. E): with probability 1/2 a node mutation that replaces 1,
// 2, 4, 8 or 16 operation nodes (probabilities 1/2, 1/4, 1/8, 1/16, 1/16), otherwise an edge
// mutation that re-points one operand edge. A replaced node that has consumers keeps its
// output type, so everything downstream stays type-valid (FACTS §7.9); a node nobody reads
// may become anything. Inputs and outputs are never replaced (an output's edge may move).
// Children are validated and the draw is retried until a valid child comes out.

#include <utility>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/graph/graph.h"
#include "metapg/graph/graph_inputs.h"

namespace metapg {

struct MutationOptions {
  double node_probability = 0.5;
  // (nodes replaced, probability) for a node mutation
  std::vector<std::pair<int, double>> node_counts = {
      {1, 0.5}, {2, 0.25}, {4, 0.125}, {8, 0.0625}, {16, 0.0625}};
  int max_attempts = 1000;
  // The inputs the task offers (metapg/rl/task_inputs.h). The parent is first fitted to them
  // (WithOfferedInputs), so a child can read done_t exactly where the task offers it; for
  // the paper's tasks nothing changes.
  GraphInputs inputs;
};

enum class MutationKind { kNode, kEdge };

struct MutationResult {
  Graph child;
  MutationKind kind = MutationKind::kNode;
  int count = 1;  // nodes replaced (node mutation) or edges re-pointed (1)
};

// The parent must be valid and use only the offered inputs (CheckInputsOffered). Throws
// InternalError if no valid child is found within the attempts (impossible for graphs
// holding the ten inputs).
MutationResult Mutate(const Graph& parent, Rng& rng, const MutationOptions& options = {});

}  // namespace metapg
