#include "metapg/moo/nsga2.h"

#include "metapg/core/check.h"
#include "metapg/moo/crowding.h"
#include "metapg/moo/survival.h"
#include "metapg/moo/tournament.h"

namespace metapg {
namespace {

std::vector<Objectives> ObjectivesOf(const std::vector<Nsga2Individual>& population) {
  std::vector<Objectives> points;
  points.reserve(population.size());
  for (const Nsga2Individual& individual : population) points.push_back(individual.objectives);
  return points;
}

}  // namespace

std::vector<Nsga2Individual> RunNsga2(const std::vector<std::vector<double>>& initial,
                                      const Nsga2Mutate& mutate, const Nsga2Evaluate& evaluate,
                                      const Nsga2Options& options, Rng& rng) {
  METAPG_CHECK(!initial.empty()) << "NSGA-II needs a non-empty initial population";
  std::vector<Nsga2Individual> population;
  population.reserve(initial.size());
  for (const std::vector<double>& genome : initial)
    population.push_back({genome, evaluate(genome)});

  const size_t size = population.size();
  for (size_t generation = 1; generation <= options.generations; ++generation) {
    const RankAndCrowdingResult ranked = RankAndCrowding(ObjectivesOf(population), rng);
    std::vector<Nsga2Individual> combined = population;  // R = P ∪ Q
    combined.reserve(2 * size);
    for (size_t slot = 0; slot < size; ++slot) {
      const size_t parent = CrowdedTournament(ranked.rank, ranked.crowding, rng);
      std::vector<double> child = mutate(population[parent].genome, rng);
      Objectives objectives = evaluate(child);
      combined.push_back({std::move(child), std::move(objectives)});
    }
    const std::vector<size_t> survivors = SelectSurvivors(ObjectivesOf(combined), size, rng);
    std::vector<Nsga2Individual> next;
    next.reserve(size);
    for (size_t i : survivors) next.push_back(std::move(combined[i]));
    population = std::move(next);
    if (options.on_generation) options.on_generation(generation, population);
  }
  return population;
}

}  // namespace metapg
