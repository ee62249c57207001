#pragma once

// The optional [genome] table of the experiment file: training settings that evolve with the
// graph (the paper's §4.4: "if we allow hyperparameter tuning during ... evolution"). An
// individual is then a graph and one value of each listed setting:
//
//   [genome]
//   probability = 0.25                          # a child mutates one setting instead of its graph
//   "agent.learning_rate" = [1e-4, 3e-4, 1e-3]  # the values it may take, as a tune's [grid]
//   "learner.reward_scale" = [0.1, 1, 5, 10]
//
// Every individual of P0 starts at the [training] value of each setting, which must be one of
// its values. Without the table nothing changes: the config, its hash and the search are as
// before. The search's side is metapg/search/genome.h.

#include <string>
#include <string_view>
#include <vector>

#include "metapg/config/setting_axis.h"
#include "metapg/fitness/candidate.h"

namespace metapg {

struct GenomeConfig {
  double probability = 0.25;  // that a child mutates one of its settings instead of its graph
  std::vector<SettingAxis> axes;
  bool enabled() const { return !axes.empty(); }
  bool operator==(const GenomeConfig&) const = default;
};

inline constexpr std::string_view kGenomeProbabilityDescription =
    "probability that a child mutates one of its training settings (to another listed value) "
    "instead of its graph";

// Parses the [genome] table, its values checked against `base` ([training], resolved). Errors
// are InputErrors "source:line:column: genome.KEY: ...": an unknown setting, seeds or threads,
// a value of the wrong type, an empty list, a value listed twice, a probability outside
// [0, 1], no setting at all, or none with two values or more (nothing to mutate).
GenomeConfig ParseGenomeTable(std::string_view source, const toml::table& table,
                              const CandidateOptions& base);

// Empty when every setting's value in `base` (where each individual starts) is one of its
// values; else the one-line reason, naming the first setting that is not.
std::string GenomeStartProblem(const GenomeConfig& genome, const CandidateOptions& base,
                               std::string* key = nullptr);

}  // namespace metapg
