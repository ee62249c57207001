#pragma once

// A minimal generic NSGA-II over real vectors, for tests and as the reference for how the
// primitives fit together. Each generation (mutation only, no crossover, one child per
// parent slot, as MetaPG's Offspring step, FACTS §7 item 10):
//   rank and crowding of P → |P| crowded tournaments → mutate each winner → evaluate the
//   children Q → P = SelectSurvivors(P ∪ Q, |P|).
// MetaPG's own evolution loop (search/) uses the same primitives with graphs and a store.

#include <cstddef>
#include <functional>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/moo/objectives.h"

namespace metapg {

struct Nsga2Individual {
  std::vector<double> genome;
  Objectives objectives;  // maximized
};

// Returns a child of `parent`; must draw all its randomness from `rng`.
using Nsga2Mutate = std::function<std::vector<double>(const std::vector<double>& parent, Rng&)>;
// Objectives to maximize; deterministic.
using Nsga2Evaluate = std::function<Objectives(const std::vector<double>& genome)>;

struct Nsga2Options {
  size_t generations = 100;
  // Called after each generation's survival with the generation number (1-based) and P.
  std::function<void(size_t, const std::vector<Nsga2Individual>&)> on_generation;
};

// Evaluates `initial` and evolves it for options.generations generations; returns the final
// population (same size as `initial`), best front first.
std::vector<Nsga2Individual> RunNsga2(const std::vector<std::vector<double>>& initial,
                                      const Nsga2Mutate& mutate, const Nsga2Evaluate& evaluate,
                                      const Nsga2Options& options, Rng& rng);

}  // namespace metapg
