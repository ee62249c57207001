#pragma once

// The search space of `metapg tune` (App. G.7): a grid of training settings, each axis a
// key of TrainingSettings() with the values to try, and an optional successive-halving
// schedule. The default is the paper's Table 7 grid (3 × 3 × 3 × 3 × 4 = 324
// configurations), or its on-policy counterpart (OnPolicyTable7Space). A space file is TOML:
//
//   [grid]                              # keys of `metapg train --list-settings`
//   "learner.discount" = [0.9, 0.99]
//   "learner.batch" = [32, 64]
//   [halving]                           # optional: short rungs before the full budget
//   episodes = [20]                     # training episodes of each short rung
//   seeds = [1]                         # training seeds (the first of S_train) of each
//   keep = 0.25                         # fraction promoted by f_perf, and again by f_gen
//
// Values are stored as the settings table writes them (GetSetting), so 0.99 and 9.9e-1 are
// the same configuration. Errors are InputErrors naming "file:line:column: field".

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "metapg/config/setting_axis.h"
#include "metapg/core/trainer_family.h"
#include "metapg/fitness/candidate.h"

namespace metapg {

// An axis of the grid: a setting and its values, as [genome] writes them too (setting_axis.h).
using TuneAxis = SettingAxis;

// A budget of training: episodes per seed and how many of S_train (the first ones).
struct TrialBudget {
  int episodes = 0;
  int seeds = 0;
  bool operator==(const TrialBudget&) const = default;
};

struct HalvingSchedule {
  std::vector<TrialBudget> rungs;  // the short rungs, in order; the full budget comes last
  double keep = 1.0 / 3.0;
  bool enabled() const { return !rungs.empty(); }
  bool operator==(const HalvingSchedule&) const = default;
};

struct TuneSpace {
  std::vector<TuneAxis> axes;
  HalvingSchedule halving;
  bool operator==(const TuneSpace&) const = default;
};

// (key, value) pairs in axis order: one point of the grid.
using Configuration = std::vector<std::pair<std::string, std::string>>;

// Table 7: γ, batch, learning rate, τ, reward scale.
TuneSpace Table7Space();

// Table 7 for the rollout trainer (train.family = on_policy), which reads neither learner.batch,
// agent.learning_rate, agent.tau nor learner.reward_scale: γ, rollout.minibatches (16, 8, 4:
// Table 7's batches of 32, 64, 128 rows of the default 4 x 128 rollout) and
// rollout.learning_rate with Table 7's values; τ and the reward scale have no counterpart
// (no target networks, unscaled rewards). 27 configurations.
TuneSpace OnPolicyTable7Space();

// The space `metapg tune` and `transfer` search without --space: Table 7 for the family.
TuneSpace DefaultTuneSpace(TrainerFamily family);

// Checks every value by applying it to `base` (the settings the tune starts from), and the
// halving rungs against its budget (episodes and seeds at most the full ones).
TuneSpace ParseTuneSpace(std::string_view toml_text, std::string_view source,
                         const CandidateOptions& base);
TuneSpace LoadTuneSpace(const std::string& path, const CandidateOptions& base);

// Every configuration, the first axis varying slowest; the index is a configuration's id.
std::vector<Configuration> EnumerateConfigurations(const TuneSpace& space);
size_t CountConfigurations(const TuneSpace& space);

nlohmann::json TuneSpaceToJson(const TuneSpace& space);
// Throws nlohmann::json::exception on a malformed document.
TuneSpace TuneSpaceFromJson(const nlohmann::json& json);

// "learner.discount=0.99 learner.batch=64"
std::string ConfigurationText(const Configuration& configuration);

}  // namespace metapg
