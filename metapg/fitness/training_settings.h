#pragma once

// The settings of a candidate evaluation by name, as a user writes them on the command line
// (`--set learner.batch=128`) or in a config file: one table of keys, each with its
// description, applied to CandidateOptions. Presets give the paper's numbers (Tables 2-3)
// or a scaled-down laptop version of the same configuration.

#include <string>
#include <string_view>
#include <vector>

#include "metapg/fitness/candidate.h"

namespace metapg {

struct SettingInfo {
  std::string_view key;
  std::string_view description;
};

// Every key ApplySetting accepts, in a fixed order.
const std::vector<SettingInfo>& TrainingSettings();

// Sets one key from its text value; throws InputError naming the key and what was expected.
void ApplySetting(CandidateOptions& options, std::string_view key, std::string_view value);

// Applies command-line overrides in order, each "KEY=VALUE" (`--set`, repeatable) as
// ApplySetting does; one without '=' is an InputError naming it.
void ApplySettings(CandidateOptions& options, const std::vector<std::string>& key_values);

// The current value of a key as text (for writing resolved configs back).
std::string GetSetting(const CandidateOptions& options, std::string_view key);

// "paper": App. F Table 3 and Table 2 for the environment (256×256, batch 64 or 128 for
// Walker, reward scale 5, 10,000 warm-up samples, 10 seeds, 20 evaluation episodes), with
// the update's products in bf16 on the CPU's matrix engine (engine.precision; the commands
// that train refuse it at start where there is none).
// "quick": the same configuration scaled down to finish on a laptop in a minute or two
// (64×64 networks, shorter training, 3 seeds, 5 evaluation episodes, 200-step Pendulum),
// in f32 (any CPU).
CandidateOptions PresetOptions(std::string_view preset, const std::string& env);

}  // namespace metapg
