#pragma once

// The functional hash of App. B: the identity of an algorithm. The graph's canonical form
// is run on a fixed synthetic batch of 16 with fixed network weights (targets differ from
// the online critics, so that rewiring Q1 to Qtarg1 shows) and fixed sampling noise (tied
// to each sample's expression); the gradients of L_π w.r.t. the policy and of L_Q w.r.t.
// Q1 and Q2 are quantized and hashed. In the batch, every third next state is terminal
// (done_t = 1), for the graphs that read done_t. Graphs that differ only in form get the same hash,
// because they compute bit for bit the same gradients.
//
// A graph holding the on-policy inputs (graph_inputs.h) is probed on a rollout: the batch is
// one environment's steps in time order with episode ends inside (the terminations above and
// a truncation), behaviour log-probabilities that put ratios on both sides of PPO's clip,
// rollout values, and GAE advantages and returns over those ends; v's gradient joins the hash.
// Off-policy graphs see exactly the batch they always saw.

#include <cstdint>
#include <string>

#include "metapg/graph/graph.h"

namespace metapg {

struct FunctionalHashOptions {
  int batch = 16;  // App. B
  int obs_dim = 3;
  int action_dim = 2;
  int num_actions = 3;  // a graph for discrete actions: its networks' action axis
  int hidden = 16;
  uint64_t seed = 0x6d657461706721ULL;
  // each gradient is rounded to this fraction of its block's largest magnitude
  double relative_quantum = 1e-6;
};

struct FunctionalHash {
  bool valid = false;
  std::string reason;  // why the graph is invalid, when it is
  uint64_t value = 0;
  std::string hex() const;  // 16 lowercase hex digits
};

// The graph must be structurally valid (Validate); invalid-by-gradient graphs are reported
// through the result, not thrown.
FunctionalHash ComputeFunctionalHash(const Graph& graph, const FunctionalHashOptions& options = {});

}  // namespace metapg
