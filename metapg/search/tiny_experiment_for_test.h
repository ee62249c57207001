#pragma once

// The tests' tiny experiment: a whole evolution in about a second (tiny networks, 50-step
// Pendulum, 4 + 4 individuals, 2 training and 2 validation seeds).

#include <string>

#include "metapg/config/experiment_config.h"

namespace metapg {

inline constexpr const char* kTinyExperimentToml = R"(
[experiment]
env = "pendulum_v1"
preset = "quick"
population = 4
offspring = 4
generations = 2
validation_seeds = [100, 101]
[training]
"env.episode_length" = 50
"train.episodes" = 3
"train.min_replay" = 64
"learner.batch" = 16
"agent.hidden" = [8, 8]
"eval.episodes" = 2
"seeds" = [0, 1]
"early_stop.enabled" = false
)";

inline ExperimentConfig TinyExperimentConfig() {
  return ParseExperimentConfig(kTinyExperimentToml, "tiny.toml");
}

// The same with training settings in the genome (metapg/search/genome.h): half the children
// move the learning rate or the reward scale instead of the graph.
inline ExperimentConfig TinyGenomeExperimentConfig() {
  return ParseExperimentConfig(std::string(kTinyExperimentToml) + R"(
[genome]
probability = 0.5
"agent.learning_rate" = [3e-4, 1e-3]
"learner.reward_scale" = [1, 5]
)",
                               "tiny_genome.toml");
}

}  // namespace metapg
