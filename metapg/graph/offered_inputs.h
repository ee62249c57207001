#pragma once

// A graph meets a task: the task offers some inputs (graph_inputs.h), and a graph may only
// use those. Mutation fits its parents to the task's inputs, so that it draws done_t exactly
// where the task offers it; loading a graph for a task refuses one that uses an input the
// task cannot feed.

#include <string_view>

#include "metapg/graph/graph.h"
#include "metapg/graph/graph_inputs.h"

namespace metapg {

// Throws GraphError "SOURCE: the graph is typed for discrete actions; the task TASK has
// continuous actions" when the spaces differ, else "SOURCE: node 10 (done_t): the task TASK
// does not offer this input; it offers the paper's ten inputs" for the first input the graph
// uses (an output reads it) that `offered` lacks. An input the graph holds but does not use
// is no error.
void CheckInputsOffered(const Graph& graph, const GraphInputs& offered, std::string_view source,
                        std::string_view task);

// The graph holding exactly the offered inputs: an optional input it holds but `offered`
// lacks is dropped (a dead node that read it reads the first remaining input of its type
// instead), one `offered` has and it lacks is added, and the operations are renumbered. What
// the graph computes does not change. The graph must be valid and use only offered inputs
// (CheckInputsOffered), of offered.action_space. A graph that already holds exactly `offered`
// comes back unchanged.
Graph WithOfferedInputs(const Graph& graph, const GraphInputs& offered);

}  // namespace metapg
