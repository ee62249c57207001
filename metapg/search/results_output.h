#pragma once

// What an experiment leaves in its output directory (issue: evolve, item 8): pareto.json and
// pareto.csv with every meta-validated algorithm (stability-adjusted and raw scores on
// meta-training and meta-validation; the warm start marked), and for each Pareto-optimal
// algorithm and the warm start its graph file, its equations and its DOT drawing.

#include <string>
#include <vector>

#include "metapg/search/evolution.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

void WriteResults(const std::string& dir, const std::vector<ParetoEntry>& entries,
                  ExperimentStore& store);

// The table `metapg evolve` prints at the end and `metapg show` prints any time.
std::string FormatParetoTable(const std::vector<ParetoEntry>& entries);

// While an experiment runs: the first front of everything meta-trained so far.
std::string FormatTrainingFront(ExperimentStore& store);

}  // namespace metapg
