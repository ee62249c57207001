#pragma once

// The batching, action and fault contract of batched_env.h for an environment whose instances
// are separate objects outside metapg (a plugin's handles, Python objects): a subclass supplies
// one instance's reset and step, and this class does the rest. An instance whose call failed
// is "broken" until its next Reset: its steps report kFaultEnvError without calling it, so a
// failure ends that evaluation's episode, never the run.

#include <cstdint>
#include <string>
#include <vector>

#include "metapg/env/batched_env.h"

namespace metapg {

class ExternalEnv : public BatchedEnv {
 public:
  void Reset(int instance, float* obs) override;
  void Step(const float* actions, const StepOutput& out) override;
  void BreakStateForTest(int instance) override;

 protected:
  // seeds: each instance's EnvInstanceConfig seed, given to its first reset.
  ExternalEnv(EnvSpec spec, std::vector<EnvInstanceConfig> instances, int episode_length);

  // One instance's reset: writes obs_dim floats. On failure returns false with a one-line
  // message in `error`.
  virtual bool ResetInstance(int instance, uint64_t seed, bool has_seed, float* obs,
                             std::string& error) = 0;
  // One step; action holds action_dim sanitized values (a discrete task: the index).
  virtual bool StepInstance(int instance, const float* action, float* obs, double& reward,
                            bool& terminated, std::string& error) = 0;

 private:
  static std::vector<uint64_t> Seeds(const std::vector<EnvInstanceConfig>& instances);
  void Fail(int instance, std::string message, float* obs);

  std::vector<uint64_t> seeds_;
  std::vector<uint8_t> seeded_;
  std::vector<uint8_t> broken_;
  std::vector<float> action_;
};

}  // namespace metapg
