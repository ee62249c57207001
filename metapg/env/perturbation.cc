#include "metapg/env/perturbation.h"

#include "metapg/core/error.h"

namespace metapg {

std::vector<double> Tenths(int first, int last) {
  std::vector<double> values;
  for (int k = first; k <= last; ++k) values.push_back(k / 10.0);
  return values;
}

std::vector<double> LogSymmetricSweep(double center, const std::vector<double>& factors) {
  std::vector<double> values;
  for (auto it = factors.rbegin(); it != factors.rend(); ++it) values.push_back(center / *it);
  values.push_back(center);
  for (double f : factors) values.push_back(center * f);
  return values;
}

void ValidateFamily(const EnvSpec& spec, const PerturbationFamily& family) {
  ResolveParams(spec, family.train);
  for (const ParamSweep& sweep : family.sweeps) {
    const std::string where = "env '" + spec.name + "' sweep '" + sweep.name + "'";
    if (FindParam(spec, sweep.param) == nullptr) {
      throw InputError(where + ": unknown parameter '" + sweep.param + "'");
    }
    if (sweep.values.empty()) throw InputError(where + ": values is empty");
    for (double value : sweep.values) ResolveParams(spec, {{sweep.param, value}});
  }
}

std::vector<EnvParams> SweepConfigs(const EnvSpec& spec, const PerturbationFamily& family,
                                    const ParamSweep& sweep) {
  const EnvParams train = ResolveParams(spec, family.train);
  std::vector<EnvParams> configs;
  for (double value : sweep.values) {
    EnvParams params = train;
    params[sweep.param] = value;
    configs.push_back(ResolveParams(spec, params));
  }
  return configs;
}

}  // namespace metapg
