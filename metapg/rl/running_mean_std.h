#pragma once

// Running mean and variance per dimension, merged a batch at a time, as the RunningMeanStd
// behind Gymnasium's NormalizeObservation and NormalizeReward (the wrappers CleanRL's
// ppo_continuous_action.py uses, FACTS §10.D): it starts at mean 0, variance 1 and a count
// of 1e-4 (a pseudo-count, so the first batch nearly replaces the prior), and merges a batch
// of n rows with mean m_b and population variance v_b by the parallel-variance rule
// (Chan et al.; Welford's update when n = 1):
//   δ = m_b − m,  N = c + n,  m' = m + δ·n/N,
//   v' = (v·c + v_b·n + δ²·c·n/N) / N,  c' = N.
// The variance is the population one of everything seen (plus the prior's weight 1e-4).
// In double throughout; deterministic.

#include <vector>

namespace metapg {

class RunningMeanStd {
 public:
  explicit RunningMeanStd(int dim, double initial_count = 1e-4);

  // Merges rows [count, dim] (row-major floats).
  void Update(const float* rows, int count);
  // Merges one batch given by its moments (mean and population variance per dim) and size.
  void UpdateFromMoments(const double* batch_mean, const double* batch_var, double batch_count);

  int dim() const { return static_cast<int>(mean_.size()); }
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& var() const { return var_; }
  double count() const { return count_; }

 private:
  std::vector<double> mean_, var_;
  double count_;
  std::vector<double> batch_mean_, batch_var_;  // scratch for Update
};

}  // namespace metapg
