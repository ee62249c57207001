#include "metapg/moo/nsga2.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/problems/dtlz.hpp>
#include <pagmo/utils/hypervolume.hpp>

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

// Three objectives: DTLZ2 (Deb et al. 2002) with pagmo2 as the oracle twice over: its dtlz
// problem gives the objectives (minimized, negated here) and its own NSGA-II, run on the same
// budget, the hypervolume a sound implementation reaches. The true front is the positive
// octant of the unit sphere: with reference (1.1, 1.1, 1.1) its hypervolume is 1.1³ − π/6,
// the bound no finite set reaches.
TEST(Nsga2Test, ApproachesTheDtlz2FrontInThreeObjectivesLikePagmo) {
  const size_t variables = 12, population = 60, generations = 300;
  const pagmo::problem dtlz2{pagmo::dtlz(/*prob_id=*/2, variables, /*fdim=*/3)};
  const auto evaluate = [&](const std::vector<double>& x) {
    Objectives f = dtlz2.fitness(x);
    for (double& v : f) v = -v;
    return f;
  };
  const Objectives reference = {-1.1, -1.1, -1.1};
  const double true_hv = 1.1 * 1.1 * 1.1 - std::numbers::pi / 6.0;

  Rng rng(65);
  const std::vector<Nsga2Individual> ours = RunNsga2(
      RandomGenomes(population, variables, rng), GaussianMutation(/*sigma=*/0.1), evaluate,
      [&] {
        Nsga2Options o;
        o.generations = generations;
        return o;
      }(),
      rng);
  ASSERT_EQ(ours.size(), population);
  for (const Nsga2Individual& i : ours) ASSERT_EQ(i.objectives.size(), 3u);
  const double our_hv = Hypervolume(ObjectivesOf(ours), reference);

  pagmo::population theirs(dtlz2, population, /*seed=*/65);
  theirs = pagmo::algorithm(pagmo::nsga2(generations, 0.95, 10., 1.0 / variables, 20., 65))
               .evolve(theirs);
  // pagmo's hypervolume of its own minimized points, only those inside the reference box
  std::vector<std::vector<double>> inside;
  for (const std::vector<double>& f : theirs.get_f()) {
    if (std::all_of(f.begin(), f.end(), [](double v) { return v < 1.1; })) inside.push_back(f);
  }
  const double pagmo_hv = pagmo::hypervolume(inside).compute({1.1, 1.1, 1.1});
  std::printf("DTLZ2, 3 objectives: ours %.4f, pagmo's NSGA-II %.4f, true front %.4f\n", our_hv,
              pagmo_hv, true_hv);
  EXPECT_LE(our_hv, true_hv + 1e-9);
  // 60 points cannot cover the sphere: both reach about 84% of the continuous front's volume
  EXPECT_GE(our_hv, 0.8 * true_hv);
  EXPECT_GE(our_hv, 0.95 * pagmo_hv);
  // converged: the points lie on the unit sphere (the front) on average, none far behind it
  double mean_norm = 0.0, max_norm = 0.0;
  for (const Nsga2Individual& i : ours) {
    double norm = 0.0;
    for (double v : i.objectives) norm += v * v;
    mean_norm += std::sqrt(norm) / static_cast<double>(ours.size());
    max_norm = std::max(max_norm, std::sqrt(norm));
  }
  std::printf("distance from the origin: mean %.4f, largest %.4f\n", mean_norm, max_norm);
  EXPECT_LT(mean_norm, 1.02);
  EXPECT_LT(max_norm, 1.15);
}

}  // namespace
}  // namespace metapg
