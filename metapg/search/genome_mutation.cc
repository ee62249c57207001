#include "metapg/search/genome_mutation.h"

#include "metapg/core/check.h"
#include "metapg/graph/offered_inputs.h"

namespace metapg {

GenomeChild MutateGenome(const Graph& graph, const GenomeValues& values, Rng& rng,
                         const MutationOptions& mutation, const GenomeConfig& genome) {
  if (!genome.enabled()) return {Mutate(graph, rng, mutation).child, values, false};
  METAPG_CHECK(values.size() == genome.axes.size())
      << values.size() << " genome values for " << genome.axes.size() << " settings";
  if (!rng.Bernoulli(genome.probability))
    return {Mutate(graph, rng, mutation).child, values, false};
  std::vector<size_t> changeable;
  for (size_t a = 0; a < genome.axes.size(); ++a) {
    if (genome.axes[a].values.size() >= 2) changeable.push_back(a);
  }
  METAPG_CHECK(!changeable.empty()) << "a [genome] with no setting of two values";
  const size_t a = changeable[rng.UniformInt(changeable.size())];
  const SettingAxis& axis = genome.axes[a];
  std::vector<const std::string*> others;
  for (const std::string& v : axis.values) {
    if (v != values[a].second) others.push_back(&v);
  }
  GenomeChild child{WithOfferedInputs(graph, mutation.inputs), values, true};
  child.values[a].second = *others[rng.UniformInt(others.size())];
  return child;
}

}  // namespace metapg
