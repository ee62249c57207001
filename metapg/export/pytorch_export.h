#pragma once

// Exports a loss graph as a readable, dependency-free PyTorch module (only `torch`): one
// function
//   losses(policy, q1, q2, q1_target, q2_target, batch, gamma, noise=None, generator=None)
//       -> (loss_pi, loss_q)
// whose docstring is the paper's equations (metapg/graph/equation_printer.h). The graph is
// exported in the canonical form the interpreter runs (metapg/graph/canonical.h): the live
// subgraph only, common subexpressions merged. Every op is written in the numerically safe
// form of its kernel (metapg/loss/op_kernels.cc), and the gradient routing is the
// interpreter's: loss_pi.backward() reaches the policy's parameters only, loss_q.backward()
// those of q1 and q2 only, the target critics never (docs/EXPORT.md).
//
// A graph for continuous actions takes ACME's tanh-Gaussian policy and critics
// q(states, actions); one for discrete actions a policy of n logits, critics q(states) with a
// value per action and actions as indices, as the interpreter's categorical kernels
// (metapg/loss/discrete_kernels.cc). The graph's action space picks the helpers, nothing else.

#include <string>

#include "metapg/graph/graph.h"

namespace metapg {

struct PytorchExportOptions {
  // Where the graph came from (a file name, "sac"), named in the module's docstring.
  std::string source = "a metapg loss graph";
};

// Whether ExportPytorch writes this graph: one for the off-policy trainer, in either action
// space (a graph reading the on-policy inputs is refused).
bool CanExportPytorch(const Graph& graph);

// The Python source of the module. The graph must be valid (Validate); throws GraphError
// otherwise, and InputError, naming options.source, where CanExportPytorch is false.
std::string ExportPytorch(const Graph& graph, const PytorchExportOptions& options = {});

}  // namespace metapg
