#pragma once

// Prints a graph as equations in the paper's notation. Nodes used more than once get a name
// in a where-clause, samples print as ã_t / ã_t+1, so SAC reads as App. D's Eq. 8-9:
//   L_π = E[log π(ã_t|s_t) − min(Q1(s_t, ã_t), Q2(s_t, ã_t))]
//   L_Q = E[(y1 − Q1(s_t, a_t))²] + E[(y1 − Q2(s_t, a_t))²]
//   where y1 = sg(r_t + γ·(min(Qtarg1(s_t+1, ã_t+1), Qtarg2(s_t+1, ã_t+1)) − ...))
// Only the nodes that reach an output are printed.

#include <string>

#include "metapg/graph/graph.h"

namespace metapg {

// Valid graphs only (see Validate).
std::string PrintEquations(const Graph& graph);

// One node's expression with every operand expanded (no where-clause names), e.g. for
// the conformance suite's check of each op's printing.
std::string PrintExpression(const Graph& graph, int node);

}  // namespace metapg
