#pragma once

// Fitness of a candidate algorithm from the returns its trained agents earned (paper §3.1):
// every episode return is clipped to the environment's bounds and mapped to [0, 1];
//   f_perf  (Eq. 1) = mean normalized return on the training configuration,
//   f_gen   (Eq. 2) = mean over a sweep's configurations of their mean normalized return,
//                     averaged over the sweeps (Pendulum has two, mass and length: App. C),
// and each is stability-adjusted over seeds (Eq. 3): mean − κ·std (population std). A
// diverged seed scores 0 on both. f_sample, the optional third objective (sample_efficiency.h),
// is adjusted the same way.

#include <string>
#include <vector>

#include "metapg/env/env_spec.h"  // ReturnBounds
#include "metapg/rl/evaluation.h"

namespace metapg {

// clip(episode_return, min, max) mapped linearly to [0, 1]; NaN maps to 0.
double NormalizeReturn(double episode_return, const ReturnBounds& bounds);

struct SeedScore {
  double perf = 0.0;
  double gen = 0.0;
  double sample = 0.0;  // f_sample (sample_efficiency.h); 0 when diverged
};

// Eq. 1 and Eq. 2 for one seed.
SeedScore ScoreSeed(const EvaluationReturns& returns, const ReturnBounds& bounds);

struct StabilityAdjusted {
  double perf = 0.0;  // mean − κ·std over seeds
  double gen = 0.0;
  double perf_mean = 0.0, perf_std = 0.0;
  double gen_mean = 0.0, gen_std = 0.0;
  double sample = 0.0, sample_mean = 0.0, sample_std = 0.0;
  int seeds = 0;
};

// Eq. 3 over the seeds' scores (diverged seeds enter as 0); no seeds gives all zeros.
StabilityAdjusted AdjustForStability(const std::vector<SeedScore>& scores, double kappa = 1.0);

// App. E's early stop: seeds are trained in chunks; after the first chunk a candidate whose
// mean f_perf is below the threshold is not trained on the remaining seeds.
struct EarlyStopOptions {
  int first_chunk = 3;
  // a tenth of the normalized return range: such a candidate has learned next to nothing.
  double threshold = 0.1;
  bool enabled = true;
};
bool ShouldStopEarly(const std::vector<SeedScore>& done, const EarlyStopOptions& options);

}  // namespace metapg
