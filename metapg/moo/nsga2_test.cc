#include "metapg/moo/nsga2.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "metapg/moo/hypervolume.h"
#include "metapg/moo/non_dominated_sort.h"

namespace metapg {
namespace {

// ZDT1 (Zitzler, Deb, Thiele 2000), negated for maximization: f1 = x1,
// g = 1 + 9 mean(x2..xn), f2 = g (1 - sqrt(f1 / g)), both minimized in the original.
Objectives Zdt1(const std::vector<double>& x) {
  double tail = 0.0;
  for (size_t i = 1; i < x.size(); ++i) tail += x[i];
  const double g = 1.0 + 9.0 * tail / double(x.size() - 1);
  const double f1 = x[0];
  const double f2 = g * (1.0 - std::sqrt(f1 / g));
  return {-f1, -f2};
}

// Clipped Gaussian mutation: each variable moves with probability 1/n by N(0, sigma²).
Nsga2Mutate GaussianMutation(double sigma) {
  return [sigma](const std::vector<double>& parent, Rng& rng) {
    std::vector<double> child = parent;
    const double p = 1.0 / double(parent.size());
    bool changed = false;
    for (double& v : child) {
      if (rng.Bernoulli(p)) {
        v = std::clamp(v + sigma * rng.Normal(), 0.0, 1.0);
        changed = true;
      }
    }
    if (!changed) {  // never a clone: move one variable
      double& v = child[rng.UniformInt(child.size())];
      v = std::clamp(v + sigma * rng.Normal(), 0.0, 1.0);
    }
    return child;
  };
}

std::vector<std::vector<double>> RandomGenomes(size_t count, size_t variables, Rng& rng) {
  std::vector<std::vector<double>> genomes(count, std::vector<double>(variables));
  for (auto& g : genomes) {
    for (double& v : g) v = rng.Uniform();
  }
  return genomes;
}

std::vector<Objectives> ObjectivesOf(const std::vector<Nsga2Individual>& population) {
  std::vector<Objectives> points;
  for (const Nsga2Individual& individual : population) points.push_back(individual.objectives);
  return points;
}

const Objectives kReference = {-1.1, -1.1};  // (1.1, 1.1) in ZDT1's minimization frame

// The true front's hypervolume, computed on a dense sample of f2 = 1 - sqrt(f1) (the value
// of the continuous front, 1.21 - 1/3, is approached from below).
double TrueFrontHypervolume(size_t samples) {
  std::vector<Objectives> front;
  for (size_t i = 0; i < samples; ++i) {
    const double f1 = double(i) / double(samples - 1);
    front.push_back({-f1, -(1.0 - std::sqrt(f1))});
  }
  return Hypervolume(front, kReference);
}

TEST(Nsga2Test, TrueZdt1FrontHypervolumeConverges) {
  EXPECT_NEAR(TrueFrontHypervolume(100001), 1.21 - 1.0 / 3.0, 1e-4);
}

TEST(Nsga2Test, ApproachesTheZdt1Front) {
  const size_t variables = 30, population = 60, generations = 600;
  Rng rng(61);
  const std::vector<std::vector<double>> initial = RandomGenomes(population, variables, rng);
  std::vector<Objectives> initial_points;
  for (const std::vector<double>& genome : initial) initial_points.push_back(Zdt1(genome));
  const double initial_hv = Hypervolume(initial_points, kReference);
  std::vector<double> trace;
  Nsga2Options options;
  options.generations = generations;
  options.on_generation = [&](size_t generation, const std::vector<Nsga2Individual>& p) {
    if (generation % 100 == 0) trace.push_back(Hypervolume(ObjectivesOf(p), kReference));
  };
  const std::vector<Nsga2Individual> final_population =
      RunNsga2(initial, GaussianMutation(/*sigma=*/0.1), Zdt1, options, rng);
  ASSERT_EQ(final_population.size(), population);

  const double true_hv = TrueFrontHypervolume(100001);
  const double final_hv = Hypervolume(ObjectivesOf(final_population), kReference);
  for (size_t i = 0; i < trace.size(); ++i) {
    std::printf("generation %zu: hypervolume %.4f\n", 100 * (i + 1), trace[i]);
  }
  std::printf("final %.4f, true front %.4f (%.2f%%)\n", final_hv, true_hv,
              100.0 * final_hv / true_hv);
  EXPECT_GT(final_hv, initial_hv);
  EXPECT_GE(final_hv, 0.97 * true_hv);
  EXPECT_LE(final_hv, true_hv + 1e-9);
}

TEST(Nsga2Test, SameSeedSameRun) {
  auto run = [](uint64_t seed) {
    Rng rng(seed);
    const std::vector<std::vector<double>> initial = RandomGenomes(20, 10, rng);
    Nsga2Options options;
    options.generations = 30;
    return RunNsga2(initial, GaussianMutation(/*sigma=*/0.2), Zdt1, options, rng);
  };
  const std::vector<Nsga2Individual> a = run(62), b = run(62), c = run(63);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].genome, b[i].genome) << i;
    EXPECT_EQ(a[i].objectives, b[i].objectives) << i;
    if (a[i].genome != c[i].genome) differs = true;
  }
  EXPECT_TRUE(differs);
}

TEST(Nsga2Test, IdenticalStartKeepsPopulationSizeAndSpreads) {
  // MetaPG's start: every individual is the same; selection must still work.
  Rng rng(64);
  const std::vector<std::vector<double>> initial(40, std::vector<double>(10, 0.5));
  Nsga2Options options;
  options.generations = 20;
  const std::vector<Nsga2Individual> final_population =
      RunNsga2(initial, GaussianMutation(/*sigma=*/0.1), Zdt1, options, rng);
  ASSERT_EQ(final_population.size(), 40u);
  const NonDominatedSorting sorting = NonDominatedSort(ObjectivesOf(final_population));
  EXPECT_GT(sorting.fronts[0].size(), 1u);
}

}  // namespace
}  // namespace metapg
