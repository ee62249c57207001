#pragma once

// What an environment is, independent of any instance: its dimensions, rollout length, the
// return bounds used to normalize fitness, and the physical parameters it accepts.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "metapg/core/action_space.h"

namespace metapg {

// Physical parameters of one instance by name, e.g. {{"pole_length", 1.0}}. A name left out
// takes the default from the EnvSpec (see ResolveParams).
using EnvParams = std::map<std::string, double>;

struct ParamSpec {
  std::string name;
  double default_value = 0.0;
  // accepted values, inclusive; anything outside is an InputError.
  double min_value = 0.0;
  double max_value = 0.0;
  std::string description;
};

// Episode returns are clipped to [min, max] and mapped linearly to [0, 1] for fitness (paper
// Table 2). These are the defaults; a config may override them.
struct ReturnBounds {
  double min = 0.0;
  double max = 1.0;
};

struct EnvSpec {
  std::string name;
  std::string description;
  int obs_dim = 0;
  // floats per instance in the action buffer: 1 for a discrete task.
  int action_dim = 0;
  ActionSpace action_space = ActionSpace::kContinuous;
  // discrete only: the number of actions n; 0 for a continuous task.
  int num_actions = 0;
  // steps per episode: the time limit, after which a step reports `truncated`. A task with
  // can_terminate may also end earlier, by its own rule (a terminal state).
  int episode_length = 0;
  // true when episodes can end by the task's rule, not only by the time limit. The paper's
  // tasks never terminate.
  bool can_terminate = false;
  // simulated seconds per environment step.
  double control_timestep = 0.0;
  ReturnBounds return_bounds;
  // the range every single step's reward lies in (dm_control tasks: [0, 1]).
  ReturnBounds reward_range;
  std::vector<ParamSpec> params;
};

// The spec's entry for a parameter, or nullptr.
const ParamSpec* FindParam(const EnvSpec& spec, std::string_view name);

// Every parameter of the spec, taking values from `given` and defaults for the rest. Throws
// InputError for a name the spec does not know or a value outside its range.
EnvParams ResolveParams(const EnvSpec& spec, const EnvParams& given);

// "mass=1 length=0.5", in name order, for messages and logs.
std::string ParamsToString(const EnvParams& params);

}  // namespace metapg
