// The plugin path (plugin_abi.h, plugin_env.cc) is exact: examples/pendulum_plugin gives the
// built-in pendulum_v1's episodes bit for bit. And its failures are one-line errors.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "metapg/core/error.h"
#include "metapg/core/rng.h"
#include "metapg/env/registry.h"
#include "metapg/env/trajectory_for_test.h"

namespace metapg {
namespace {

const std::string kPendulum = std::string("plugin:") + METAPG_PENDULUM_PLUGIN;
const std::string kFaulty = std::string("plugin:") + METAPG_FAULTY_PLUGIN;

using testing_util::Roll;
using testing_util::Trajectory;

TEST(PluginEnvTest, PendulumPluginEqualsBuiltinBitForBit) {
  std::vector<EnvInstanceConfig> instances = {Seeded(1), Seeded(2, {{"mass", 2.0}}),
                                              Seeded(DeriveSeed({7, 8}), {{"length", 0.4}})};
  const Trajectory builtin = Roll("pendulum_v1", instances, 3, 11);
  const Trajectory plugin = Roll(kPendulum, instances, 3, 11);
  ASSERT_EQ(builtin.obs.size(), plugin.obs.size());
  for (size_t i = 0; i < builtin.obs.size(); ++i) {
    ASSERT_EQ(builtin.obs[i], plugin.obs[i]) << "obs " << i;
  }
  EXPECT_EQ(builtin.rewards, plugin.rewards);
  EXPECT_EQ(builtin.faults, plugin.faults);
  EXPECT_EQ(builtin.truncated, plugin.truncated);
  EXPECT_EQ(builtin.terminated, plugin.terminated);
  // the NaN actions were reported as the built-in reports them.
  EXPECT_NE(std::count(plugin.faults.begin(), plugin.faults.end(), kFaultNonFiniteAction), 0);
}

TEST(PluginEnvTest, SpecAndFamilyComeFromThePlugin) {
  const EnvRegistration& plugin = FindEnv(kPendulum);
  const EnvRegistration& builtin = FindEnv("pendulum_v1");
  EXPECT_EQ(plugin.spec.name, kPendulum);
  EXPECT_EQ(plugin.spec.obs_dim, 3);
  EXPECT_EQ(plugin.spec.episode_length, 200);
  EXPECT_EQ(plugin.spec.return_bounds.min, builtin.spec.return_bounds.min);
  EXPECT_EQ(plugin.spec.return_bounds.max, builtin.spec.return_bounds.max);
  EXPECT_EQ(plugin.family.train, builtin.family.train);
  ASSERT_EQ(plugin.family.sweeps.size(), builtin.family.sweeps.size());
  for (size_t i = 0; i < plugin.family.sweeps.size(); ++i) {
    EXPECT_EQ(plugin.family.sweeps[i].param, builtin.family.sweeps[i].param);
    EXPECT_EQ(plugin.family.sweeps[i].values, builtin.family.sweeps[i].values);
  }
  // the same library, asked for twice, is loaded once.
  EXPECT_EQ(&FindEnv(kPendulum), &plugin);
  EXPECT_EQ(FindEnv(kPendulum + ":pendulum").spec.episode_length, 2000);
}

TEST(PluginEnvTest, KeywordsSetTrainingValuesSweepsAndBounds) {
  const EnvRegistration& e = FindEnv(kPendulum + " mass=2 length=0.5,*1,2 return_bounds=-1000,0");
  EXPECT_EQ(e.family.train.at("mass"), 2.0);
  EXPECT_EQ(FindParam(e.spec, "mass")->default_value, 2.0);
  EXPECT_EQ(e.family.train.at("length"), 1.0);
  ASSERT_EQ(e.family.sweeps.size(), 1u);
  EXPECT_EQ(e.family.sweeps[0].param, "length");
  EXPECT_EQ(e.family.sweeps[0].values, (std::vector<double>{0.5, 1, 2}));
  EXPECT_EQ(e.spec.return_bounds.min, -1000.0);
}

void ExpectError(const std::string& name, const std::vector<std::string>& parts) {
  try {
    FindEnv(name);
    ADD_FAILURE() << name << " loaded";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << message << " lacks: " << part;
    }
  }
}

TEST(PluginEnvTest, LoadErrorsAreOneLine) {
  ExpectError("plugin:/nonexistent/p.so", {"/nonexistent/p.so", "does not exist"});
  const std::string text = std::filesystem::temp_directory_path() /
                           ("metapg_not_a_plugin_" + std::to_string(getpid()) + ".so");
  // longer than an ELF header, so that dlopen reads it and names what is wrong
  std::ofstream(text) << std::string(256, 'x') << "\n";
  ExpectError("plugin:" + text, {"cannot load", "metapg_not_a_plugin_", "invalid ELF header"});
  std::filesystem::remove(text);
  ExpectError(std::string("plugin:") + METAPG_NO_ENV_SYMBOL_PLUGIN,
              {"does not export metapg_plugin_find"});
  ExpectError(std::string("plugin:") + METAPG_ABI_MISMATCH_PLUGIN,
              {"ABI version 999", "reads version 1", "rebuild"});
  ExpectError(kFaulty, {"has no environment by default"});
  ExpectError(kFaulty + ":nope", {"no environment named 'nope'"});
  ExpectError(kPendulum + " gravity=9", {"'gravity' is not a parameter", "mass, length"});
  ExpectError(kPendulum + " mass=0", {"mass"});
  ExpectError(kFaulty + ":create_fails mass=10", {"create", "mass too large: 10"});
}

TEST(PluginEnvTest, AFailingStepFaultsThatInstanceWithItsMessage) {
  auto env = MakeBatchedEnv(kFaulty + ":step_fails", {Seeded(0), Seeded(1)});
  std::vector<float> obs(2), actions = {0.5f, 0.5f}, rewards(2);
  std::vector<uint8_t> faults(2), truncated(2), terminated(2);
  env->ResetAll(obs.data());
  const StepOutput out{obs.data(), rewards.data(), faults.data(), truncated.data(),
                       terminated.data()};
  env->Step(actions.data(), out);
  env->Step(actions.data(), out);
  EXPECT_EQ(faults[0], kFaultNone);
  env->Step(actions.data(), out);
  EXPECT_EQ(faults[0], kFaultEnvError);
  EXPECT_EQ(faults[1], kFaultEnvError);
  const std::string described = DescribeFaults(faults[0]);
  EXPECT_NE(described.find("env_error (plugin:"), std::string::npos) << described;
  EXPECT_NE(described.find("step: ValueError: the rope broke)"), std::string::npos) << described;
  // the instance stays failed for the rest of its episode; a reset starts it again.
  env->Step(actions.data(), out);
  EXPECT_EQ(faults[0], kFaultEnvError);
  env->Reset(0, obs.data());
  env->Step(actions.data(), out);
  EXPECT_EQ(faults[0], kFaultNone);
}

// Reacher's observation against its definition: the finger's position from the joint angles
// (links of 0.12 m), plus to_target, is the target, which stays put within an episode at a
// radius in [0.05, 0.2]; the reward is 1 exactly when the finger is within 0.05 + 0.01 of it.
TEST(PluginEnvTest, ReacherObservationAndRewardFollowItsDefinition) {
  auto env = MakeBatchedEnv(std::string("plugin:") + METAPG_REACHER_PLUGIN, {Seeded(3)},
                            {.episode_length = 300});
  ASSERT_EQ(env->obs_dim(), 6);
  ASSERT_EQ(env->action_dim(), 2);
  std::vector<float> obs(6), action(2);
  float reward = 0;
  uint8_t fault = 0, truncated = 0, terminated = 0;
  Rng rng(9);
  int rewarded = 0;
  for (int episode = 0; episode < 4; ++episode) {
    env->ResetAll(obs.data());
    double target_x = 0, target_y = 0;
    for (int t = 0; t <= env->episode_length(); ++t) {
      const double q0 = obs[0], q1 = obs[1];
      const double fx = 0.12 * std::cos(q0) + 0.12 * std::cos(q0 + q1);
      const double fy = 0.12 * std::sin(q0) + 0.12 * std::sin(q0 + q1);
      const double x = fx + obs[2], y = fy + obs[3];
      if (t == 0) {
        target_x = x;
        target_y = y;
        const double radius = std::hypot(x, y);
        EXPECT_GE(radius, 0.05 - 1e-5);
        EXPECT_LE(radius, 0.20 + 1e-5);
        EXPECT_LE(std::abs(obs[1]), 160 * M_PI / 180 + 1e-5);
      } else {
        ASSERT_NEAR(x, target_x, 1e-5) << "step " << t;
        ASSERT_NEAR(y, target_y, 1e-5) << "step " << t;
        const double distance = std::hypot(obs[2], obs[3]);
        if (std::abs(distance - 0.06) > 1e-5) {
          EXPECT_EQ(reward, distance <= 0.06 ? 1.0f : 0.0f) << "step " << t;
        }
        rewarded += reward > 0;
      }
      if (t == env->episode_length()) break;
      // drive the finger toward the target (J^T of the to_target vector), with noise
      const double jx0 = -fy, jy0 = fx;
      const double jx1 = -0.12 * std::sin(q0 + q1), jy1 = 0.12 * std::cos(q0 + q1);
      action[0] = static_cast<float>(40 * (jx0 * obs[2] + jy0 * obs[3]) - 0.3 * obs[4] +
                                     rng.Uniform(-0.1, 0.1));
      action[1] = static_cast<float>(40 * (jx1 * obs[2] + jy1 * obs[3]) - 0.3 * obs[5] +
                                     rng.Uniform(-0.1, 0.1));
      env->Step(action.data(), {obs.data(), &reward, &fault, &truncated, &terminated});
      ASSERT_EQ(fault, kFaultNone);
    }
  }
  // the controller reaches the target, so both rewards occur
  EXPECT_GT(rewarded, 0);
  EXPECT_LT(rewarded, 4 * 300);
}

TEST(PluginEnvTest, ANonFiniteObservationIsAFault) {
  auto env = MakeBatchedEnv(kFaulty + ":nan_obs", {Seeded(0)});
  float obs = 0, action = 0, reward = 0;
  uint8_t fault = 0, truncated = 0, terminated = 0;
  env->ResetAll(&obs);
  env->Step(&action, {&obs, &reward, &fault, &truncated, &terminated});
  EXPECT_EQ(fault, kFaultNone);
  env->Step(&action, {&obs, &reward, &fault, &truncated, &terminated});
  EXPECT_EQ(fault, kFaultNonFiniteState);
}

}  // namespace
}  // namespace metapg
