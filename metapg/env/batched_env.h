#pragma once

// N instances of one environment stepped together. Training steps one instance per seed;
// evaluation steps seeds x episodes x configurations in lockstep. Every instance has its own
// random stream (for its initial states) and its own physical parameters. Step allocates
// nothing.
//
// Contract, per instance: Reset, then up to episode_length() Steps, at which point the step
// reports `truncated` and the caller must Reset before stepping it again (stepping past the
// end throws InternalError). Actions are in [-1, 1] and are mapped to the environment's
// actuator range; values outside are clipped, NaN/Inf is applied as 0 and reported as a fault.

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
};

// "bad_qacc|non_finite_state", or "none".
std::string DescribeFaults(uint8_t faults);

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
  // Throws InternalError unless every instance has been reset and has steps left; called
  // before a batch is stepped, so a failed check leaves every instance untouched.
  void CheckSteppable() const;
  void MarkReset(int instance) { elapsed_[instance] = 0; }
  // Counts one step; returns 1 when it was the episode's last.
  uint8_t CountStep(int instance) {
    return static_cast<uint8_t>(++elapsed_[instance] == episode_length_);
  }

 private:
  EnvSpec spec_;
  int episode_length_;
  std::vector<EnvParams> params_;
  std::vector<Rng> rngs_;
  std::vector<int> elapsed_;
};

// Clips one action component to [-1, 1]; NaN/Inf becomes 0 and sets kFaultNonFiniteAction.
inline double SanitizeAction(float action, uint8_t& faults) {
  if (!std::isfinite(action)) {
    faults |= kFaultNonFiniteAction;
    return 0.0;
  }
  return action < -1.0f ? -1.0 : (action > 1.0f ? 1.0 : static_cast<double>(action));
}

}  // namespace metapg
