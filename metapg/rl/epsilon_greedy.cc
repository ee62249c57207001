#include "metapg/rl/epsilon_greedy.h"

#include <algorithm>

namespace metapg {

double EpsilonAt(const EpsilonGreedyOptions& options, int64_t step) {
  if (options.decay_steps <= 0 || step >= options.decay_steps) return options.end;
  const double fraction = static_cast<double>(std::max<int64_t>(step, 0)) / options.decay_steps;
  return options.start + fraction * (options.end - options.start);
}

}  // namespace metapg
