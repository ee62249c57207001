#pragma once

// A child of an individual with training settings in its genome (genome.h): with the
// [genome] table's probability it keeps the parent's graph and moves one setting to another
// of its values (the setting, then the value, uniform among those that can change), else it
// mutates the graph (mutation.h) and keeps the settings. Without [genome] it is Mutate alone,
// drawing exactly what Mutate draws, so a run without the table is the run it always was.

#include "metapg/config/genome_config.h"
#include "metapg/search/genome.h"
#include "metapg/search/mutation.h"

namespace metapg {

struct GenomeChild {
  Graph graph;
  GenomeValues values;
  bool settings_mutated = false;
};

// `values` holds one listed value of each of `genome`'s settings, in its order.
GenomeChild MutateGenome(const Graph& graph, const GenomeValues& values, Rng& rng,
                         const MutationOptions& mutation, const GenomeConfig& genome);

}  // namespace metapg
