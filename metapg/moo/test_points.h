#pragma once

// Point sets shared by the moo tests: random ones and the degenerate ones MetaPG produces
// (duplicates, ties, one front, one point dominating all, all identical). Maximization.

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/moo/objectives.h"

namespace metapg::testing {

inline std::vector<Objectives> RandomPoints(size_t n, size_t m, Rng& rng) {
  std::vector<Objectives> points(n, Objectives(m));
  for (Objectives& p : points) {
    for (double& v : p) v = rng.Uniform();
  }
  return points;
}

// Points on the positive part of the unit sphere: mutually non-dominated, no ties.
inline std::vector<Objectives> SpherePoints(size_t n, size_t m, Rng& rng) {
  std::vector<Objectives> points(n, Objectives(m));
  for (Objectives& p : points) {
    double norm = 0.0;
    for (double& v : p) {
      v = std::abs(rng.Normal()) + 1e-3;
      norm += v * v;
    }
    for (double& v : p) v /= std::sqrt(norm);
  }
  return points;
}

// Named degenerate sets in m objectives, all values in [0, 1] except where noted.
inline std::vector<std::pair<std::string, std::vector<Objectives>>> DegenerateSets(size_t m,
                                                                                   Rng& rng) {
  std::vector<std::pair<std::string, std::vector<Objectives>>> sets;

  // many exact copies of a few points
  const std::vector<Objectives> pool = RandomPoints(5, m, rng);
  std::vector<Objectives> duplicates;
  for (int i = 0; i < 40; ++i) duplicates.push_back(pool[rng.UniformInt(pool.size())]);
  sets.emplace_back("duplicates", duplicates);

  // values on a coarse grid: ties in every objective, some weak dominance
  std::vector<Objectives> grid = RandomPoints(50, m, rng);
  for (Objectives& p : grid) {
    for (double& v : p) v = std::floor(v * 4.0) / 4.0;
  }
  sets.emplace_back("grid ties", grid);

  // the first objective is the same for half the points
  std::vector<Objectives> one_objective_tied = RandomPoints(30, m, rng);
  for (size_t i = 0; i < one_objective_tied.size(); i += 2) one_objective_tied[i][0] = 0.5;
  sets.emplace_back("ties in one objective", one_objective_tied);

  sets.emplace_back("single front", SpherePoints(25, m, rng));

  std::vector<Objectives> one_dominates_all = RandomPoints(30, m, rng);
  one_dominates_all[7] = Objectives(m, 2.0);
  sets.emplace_back("all dominated by one point", one_dominates_all);

  sets.emplace_back("all identical", std::vector<Objectives>(20, Objectives(m, 0.25)));
  return sets;
}

inline std::vector<Objectives> Negated(std::vector<Objectives> points) {
  for (Objectives& p : points) {
    for (double& v : p) v = -v;
  }
  return points;
}

}  // namespace metapg::testing
