#pragma once

// Perturbation families (paper §3.1, App. C, Table 2): the configuration an algorithm trains
// on and the sweeps of perturbed configurations it is scored on. A family holds one or more
// named sweeps, each varying one parameter with the others at their training values;
// f_gen is the mean over sweeps of each sweep's score (Pendulum: the mass sweep and the
// length sweep, App. C).

#include <string>
#include <vector>

#include "metapg/env/env_spec.h"

namespace metapg {

struct ParamSweep {
  std::string name;
  std::string param;
  std::vector<double> values;
};

struct PerturbationFamily {
  // E_train; names left out take the spec's defaults.
  EnvParams train;
  std::vector<ParamSweep> sweeps;
};

// {first/10, (first+1)/10, ..., last/10}, each value computed as k/10 so that no error
// accumulates (0.3 is 3/10, not 0.1+0.1+0.1).
std::vector<double> Tenths(int first, int last);

// A sweep symmetric on a log scale around `center`: center / f for each factor from the
// largest down, center, then center * f from the smallest up. {2, 4} gives center x {1/4,
// 1/2, 1, 2, 4}. Factors must be > 1, in increasing order.
std::vector<double> LogSymmetricSweep(double center, const std::vector<double>& factors);

// Throws InputError naming the sweep when a parameter is unknown, a sweep is empty or a value
// is outside the parameter's range.
void ValidateFamily(const EnvSpec& spec, const PerturbationFamily& family);

// The configurations of one sweep: the resolved training parameters with `sweep.param`
// replaced by each value in turn.
std::vector<EnvParams> SweepConfigs(const EnvSpec& spec, const PerturbationFamily& family,
                                    const ParamSweep& sweep);

}  // namespace metapg
