// NSGA-II primitives at MetaPG's sizes: R = P ∪ Q holds 2,000 points (P_max = 1,000), two
// objectives. Random points (many fronts) and all-identical points (the first generation).

#include <benchmark/benchmark.h>

#include <vector>

#include "metapg/core/rng.h"
#include "metapg/moo/crowding.h"
#include "metapg/moo/hypervolume.h"
#include "metapg/moo/non_dominated_sort.h"
#include "metapg/moo/survival.h"

namespace metapg {
namespace {

std::vector<Objectives> Points(size_t n, bool identical) {
  Rng rng(1);
  std::vector<Objectives> points(n, Objectives(2, 0.5));
  if (!identical) {
    for (Objectives& p : points) p = {rng.Uniform(), rng.Uniform()};
  }
  return points;
}

void BM_NonDominatedSort(benchmark::State& state) {
  const std::vector<Objectives> points = Points(state.range(0), state.range(1) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(NonDominatedSort(points));
}
BENCHMARK(BM_NonDominatedSort)->Args({2000, 0})->Args({2000, 1})->Unit(benchmark::kMillisecond);

void BM_RankAndCrowding(benchmark::State& state) {
  const std::vector<Objectives> points = Points(state.range(0), state.range(1) != 0);
  Rng rng(2);
  for (auto _ : state) benchmark::DoNotOptimize(RankAndCrowding(points, rng));
}
BENCHMARK(BM_RankAndCrowding)->Args({1000, 0})->Args({1000, 1})->Unit(benchmark::kMillisecond);

void BM_SelectSurvivors(benchmark::State& state) {
  const std::vector<Objectives> points = Points(state.range(0), state.range(1) != 0);
  Rng rng(3);
  for (auto _ : state) benchmark::DoNotOptimize(SelectSurvivors(points, points.size() / 2, rng));
}
BENCHMARK(BM_SelectSurvivors)->Args({2000, 0})->Args({2000, 1})->Unit(benchmark::kMillisecond);

void BM_Hypervolume(benchmark::State& state) {
  const std::vector<Objectives> points = Points(state.range(0), /*identical=*/false);
  for (auto _ : state) benchmark::DoNotOptimize(Hypervolume(points, {0.0, 0.0}));
}
BENCHMARK(BM_Hypervolume)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace metapg

BENCHMARK_MAIN();
