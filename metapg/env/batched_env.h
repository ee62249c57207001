#pragma once

// N instances of one environment stepped together. Training steps one instance per seed;
// evaluation steps seeds x episodes x configurations in lockstep. Every instance has its own
// random stream (for its initial states) and its own physical parameters. Step allocates
// nothing.
//
// Contract, per instance: Reset, then up to episode_length() Steps, at which point the step
// reports `truncated` and the caller must Reset before stepping it again (stepping past the
// end throws InternalError). A task with spec().can_terminate may end an episode earlier: the
// step reports `terminated` (obs is then a terminal state) and the caller must Reset before
// stepping the instance again (stepping it throws InternalError). A step can be both
// terminated and truncated, as in Gymnasium; terminated is what decides bootstrapping, a
// truncation never does.
//
// Actions. Continuous tasks: action_dim values in [-1, 1], mapped to the environment's
// actuator range; values outside are clipped, NaN/Inf is applied as 0 and reported as
// kFaultNonFiniteAction. Discrete tasks: one float per instance, the action index 0..n-1;
// NaN/Inf is applied as action 0 and reported as kFaultNonFiniteAction, a finite value that
// is not an integer in [0, n) is applied as action 0 and reported as kFaultBadActionIndex.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/env/env_spec.h"

namespace metapg {

// Bits of the per-instance fault report. A fault never stops the batch; the caller decides
// (a later stage scores a seed whose environment faulted as diverged).
enum EnvFault : uint8_t {
  kFaultNone = 0,
  // a state variable, the observation or the reward is NaN/Inf after the step.
  kFaultNonFiniteState = 1 << 0,
  // the caller passed a NaN/Inf action; it was applied as 0.
  kFaultNonFiniteAction = 1 << 1,
  // MuJoCo found a bad qpos / qvel / qacc and silently reset the simulation to qpos0.
  kFaultBadQpos = 1 << 2,
  kFaultBadQvel = 1 << 3,
  kFaultBadQacc = 1 << 4,
  // any other MuJoCo warning: singular inertia, contact or constraint buffer full, bad ctrl.
  kFaultSimWarning = 1 << 5,
  // discrete task: a finite action that is not an integer index in [0, n); applied as 0.
  kFaultBadActionIndex = 1 << 6,
  // an environment from outside metapg (plugin, Python) failed a call; its message is kept
  // for this thread (RecordEnvError) and DescribeFaults shows it.
  kFaultEnvError = 1 << 7,
};

// "bad_qacc|non_finite_state", or "none". With kFaultEnvError, the last message this thread
// recorded follows in parentheses.
std::string DescribeFaults(uint8_t faults);

// Keeps the one-line message of an environment error (a Python exception's last traceback
// line, a plugin's message) for this thread: an instance is stepped on the thread that reads
// its faults, so the trainer's reason names the error without a new interface.
void RecordEnvError(std::string message);
const std::string& LastEnvError();

struct EnvInstanceConfig {
  // seeds this instance's stream of initial states; episodes continue the stream.
  uint64_t seed = 0;
  // missing names take the spec's defaults.
  EnvParams params;
};

// A config with the given seed and the spec's default parameters.
inline EnvInstanceConfig Seeded(uint64_t seed, EnvParams params = {}) {
  EnvInstanceConfig config;
  config.seed = seed;
  config.params = std::move(params);
  return config;
}

// Caller-owned outputs of one Step, one row per instance.
struct StepOutput {
  float* obs = nullptr;          // [n, obs_dim]: observation after the step
  float* rewards = nullptr;      // [n]
  uint8_t* faults = nullptr;     // [n]: EnvFault bits, 0 when the step was clean
  uint8_t* truncated = nullptr;  // [n]: 1 when this step was the episode's last
  // [n]: 1 when obs is a terminal state. Required by a task with can_terminate (a null
  // pointer is an InternalError); a task that never terminates writes 0 when it is given.
  uint8_t* terminated = nullptr;
};

class BatchedEnv {
 public:
  virtual ~BatchedEnv() = default;
  BatchedEnv(const BatchedEnv&) = delete;
  BatchedEnv& operator=(const BatchedEnv&) = delete;

  const EnvSpec& spec() const { return spec_; }
  int num_instances() const { return static_cast<int>(params_.size()); }
  int obs_dim() const { return spec_.obs_dim; }
  int action_dim() const { return spec_.action_dim; }
  // steps per episode of this batch: the spec's unless EnvOptions::episode_length overrode it.
  int episode_length() const { return episode_length_; }
  // every parameter of the instance, defaults filled in.
  const EnvParams& params(int instance) const { return params_.at(instance); }
  // steps taken in the instance's current episode; -1 before its first Reset.
  int elapsed_steps(int instance) const { return elapsed_.at(instance); }
  // whether the instance's current episode ended in a terminal state.
  bool is_terminated(int instance) const { return terminated_.at(instance) != 0; }

  // Starts a new episode of one instance; writes its first observation to obs[0, obs_dim).
  virtual void Reset(int instance, float* obs) = 0;
  // Resets every instance; obs is [n, obs_dim].
  void ResetAll(float* obs);
  // Steps every instance once. actions: [n, action_dim].
  virtual void Step(const float* actions, const StepOutput& out) = 0;

  // Test hook: puts a NaN into the instance's state, so that the next Step must report a
  // fault. Lets the conformance suite check that faults are reported, never hidden.
  virtual void BreakStateForTest(int instance) = 0;

 protected:
  // params must already be resolved against the spec.
  BatchedEnv(EnvSpec spec, std::vector<EnvInstanceConfig> instances, int episode_length);

  Rng& rng(int instance) { return rngs_[instance]; }
  // Throws InternalError unless every instance has been reset, has not terminated and has
  // steps left, and unless `out` has the buffers this task writes (terminated when the task
  // can terminate); called before a batch is stepped, so a failed check leaves every instance
  // untouched.
  void CheckSteppable(const StepOutput& out) const;
  void MarkReset(int instance) {
    elapsed_[instance] = 0;
    terminated_[instance] = 0;
  }
  // Counts one step; returns 1 when it was the episode's last.
  uint8_t CountStep(int instance) {
    return static_cast<uint8_t>(++elapsed_[instance] == episode_length_);
  }
  // Records whether the step just taken ended in a terminal state and writes it to
  // out.terminated when given (CheckSteppable has made sure it is, for a task that can
  // terminate).
  void ReportTermination(int instance, bool terminal, const StepOutput& out) {
    terminated_[instance] = terminal ? 1 : 0;
    if (out.terminated != nullptr) out.terminated[instance] = terminated_[instance];
  }

 private:
  EnvSpec spec_;
  int episode_length_;
  std::vector<EnvParams> params_;
  std::vector<Rng> rngs_;
  std::vector<int> elapsed_;
  std::vector<uint8_t> terminated_;
};

// Clips one action component to [-1, 1]; NaN/Inf becomes 0 and sets kFaultNonFiniteAction.
inline double SanitizeAction(float action, uint8_t& faults) {
  if (!std::isfinite(action)) {
    faults |= kFaultNonFiniteAction;
    return 0.0;
  }
  return action < -1.0f ? -1.0 : (action > 1.0f ? 1.0 : static_cast<double>(action));
}

// The action index a discrete task applies for one buffer value: an integer in [0, n) is
// itself; NaN/Inf gives 0 and sets kFaultNonFiniteAction; any other value gives 0 and sets
// kFaultBadActionIndex.
inline int SanitizeDiscreteAction(float action, int num_actions, uint8_t& faults) {
  if (!std::isfinite(action)) {
    faults |= kFaultNonFiniteAction;
    return 0;
  }
  if (action < 0.0f || action >= static_cast<float>(num_actions) || action != std::floor(action)) {
    faults |= kFaultBadActionIndex;
    return 0;
  }
  return static_cast<int>(action);
}

}  // namespace metapg
