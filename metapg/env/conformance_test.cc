// The conformance suite every registered environment must pass, parameterized over the
// registry (as OpenSpiel's basic_tests do for games). Rollouts are short: the suite checks
// behaviour, not learning.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "metapg/core/check.h"
#include "metapg/core/error.h"
#include "metapg/core/rng.h"
#include "metapg/env/registry.h"

namespace metapg {
namespace {

// Buffers for one batch, and a helper that steps it.
struct Rollout {
  explicit Rollout(BatchedEnv& env_in)
      : env(env_in),
        n(env.num_instances()),
        obs(static_cast<size_t>(n) * env.obs_dim()),
        actions(static_cast<size_t>(n) * env.action_dim()),
        rewards(n),
        faults(n),
        truncated(n),
        // not 0 or 1, so a task that leaves it unwritten is caught.
        terminated(n, 7) {}
  void Step() {
    env.Step(actions.data(),
             {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()});
  }
  void RandomActions(Rng& rng, double scale = 1.0) {
    for (float& a : actions) a = static_cast<float>(scale * rng.Uniform(-1.0, 1.0));
  }
  BatchedEnv& env;
  int n;
  std::vector<float> obs, actions, rewards;
  std::vector<uint8_t> faults, truncated, terminated;
};

// observations and rewards of `steps` random steps from a reset.
std::vector<float> Trajectory(BatchedEnv& env, int steps, uint64_t action_seed) {
  Rollout r(env);
  Rng rng(action_seed);
  env.ResetAll(r.obs.data());
  std::vector<float> trace(r.obs);
  for (int t = 0; t < steps; ++t) {
    r.RandomActions(rng);
    r.Step();
    trace.insert(trace.end(), r.obs.begin(), r.obs.end());
    trace.insert(trace.end(), r.rewards.begin(), r.rewards.end());
  }
  return trace;
}

class ConformanceTest : public testing::TestWithParam<std::string> {
 protected:
  const EnvRegistration& entry() const { return FindEnv(GetParam()); }
};

TEST_P(ConformanceTest, SpecIsConsistent) {
  const EnvSpec& spec = entry().spec;
  EXPECT_EQ(spec.name, GetParam());
  EXPECT_GT(spec.obs_dim, 0);
  EXPECT_GT(spec.action_dim, 0);
  EXPECT_GT(spec.episode_length, 0);
  EXPECT_GT(spec.control_timestep, 0.0);
  EXPECT_LT(spec.return_bounds.min, spec.return_bounds.max);
  EXPECT_LE(spec.reward_range.min, spec.reward_range.max);
  for (const ParamSpec& p : spec.params) {
    EXPECT_LE(p.min_value, p.default_value) << p.name;
    EXPECT_LE(p.default_value, p.max_value) << p.name;
  }
  EXPECT_FALSE(entry().family.sweeps.empty());
}

TEST_P(ConformanceTest, SameSeedGivesSameTrajectory) {
  auto a = MakeBatchedEnv(GetParam(), {Seeded(3)});
  auto b = MakeBatchedEnv(GetParam(), {Seeded(3)});
  auto c = MakeBatchedEnv(GetParam(), {Seeded(4)});
  const auto ta = Trajectory(*a, 20, 99);
  EXPECT_EQ(ta, Trajectory(*b, 20, 99));
  EXPECT_NE(ta, Trajectory(*c, 20, 99));
}

TEST_P(ConformanceTest, BatchOfNEqualsNSingleInstances) {
  const PerturbationFamily& family = entry().family;
  const ParamSweep& sweep = family.sweeps.front();
  const auto configs = SweepConfigs(entry().spec, family, sweep);
  // three instances with different seeds and different physics (two share a config, so a
  // batch that shares models between equal configs is covered too).
  std::vector<EnvInstanceConfig> instances = {{.seed = 10, .params = configs.front()},
                                              {.seed = 11, .params = configs.back()},
                                              {.seed = 12, .params = configs.front()}};
  auto batch = MakeBatchedEnv(GetParam(), instances);
  Rollout r(*batch);
  Rng rng(5);
  std::vector<std::vector<float>> actions_per_step;
  batch->ResetAll(r.obs.data());
  std::vector<std::vector<float>> batch_obs = {r.obs};
  for (int t = 0; t < 15; ++t) {
    r.RandomActions(rng);
    actions_per_step.push_back(r.actions);
    r.Step();
    batch_obs.push_back(r.obs);
  }
  const int od = batch->obs_dim(), ad = batch->action_dim();
  for (int i = 0; i < 3; ++i) {
    auto single = MakeBatchedEnv(GetParam(), {instances[i]});
    Rollout s(*single);
    single->ResetAll(s.obs.data());
    for (int t = 0; t <= 15; ++t) {
      if (t > 0) {
        std::copy_n(actions_per_step[t - 1].begin() + i * ad, ad, s.actions.begin());
        s.Step();
      }
      for (int k = 0; k < od; ++k) {
        ASSERT_EQ(s.obs[k], batch_obs[t][i * od + k]) << "instance " << i << " step " << t;
      }
    }
  }
}

TEST_P(ConformanceTest, ActionsOutsideRangeAreClippedAndNanIsReported) {
  auto make = [&] { return MakeBatchedEnv(GetParam(), {Seeded(1), Seeded(2)}); };
  auto clipped = make();
  auto reference = make();
  Rollout rc(*clipped), rr(*reference);
  clipped->ResetAll(rc.obs.data());
  reference->ResetAll(rr.obs.data());
  const int ad = clipped->action_dim();
  for (int t = 0; t < 10; ++t) {
    for (int j = 0; j < 2 * ad; ++j) {
      const bool high = (j + t) % 2 == 0;
      rc.actions[j] = high ? 7.5f : -1e30f;
      rr.actions[j] = high ? 1.0f : -1.0f;
    }
    rc.Step();
    rr.Step();
    EXPECT_EQ(rc.obs, rr.obs) << "step " << t;
    EXPECT_EQ(rc.rewards, rr.rewards) << "step " << t;
    for (int i = 0; i < 2; ++i) EXPECT_EQ(rc.faults[i], kFaultNone);
  }
  // NaN is applied as 0 and reported; the other instance is untouched.
  std::fill(rc.actions.begin(), rc.actions.end(), 0.0f);
  std::fill(rr.actions.begin(), rr.actions.end(), 0.0f);
  rc.actions[0] = std::nanf("");
  rc.Step();
  rr.Step();
  EXPECT_EQ(rc.obs, rr.obs);
  EXPECT_TRUE(rc.faults[0] & kFaultNonFiniteAction);
  EXPECT_EQ(rc.faults[1], kFaultNone);
}

TEST_P(ConformanceTest, ObservationsStayFiniteUnderRandomActionsAcrossEverySweepValue) {
  const PerturbationFamily& family = entry().family;
  const EnvSpec& spec = entry().spec;
  for (const ParamSweep& sweep : family.sweeps) {
    std::vector<EnvInstanceConfig> instances;
    uint64_t seed = 100;
    for (const EnvParams& params : SweepConfigs(spec, family, sweep)) {
      instances.push_back({.seed = seed++, .params = params});
    }
    auto env = MakeBatchedEnv(GetParam(), instances);
    Rollout r(*env);
    Rng rng(7);
    env->ResetAll(r.obs.data());
    for (int t = 0; t < 30; ++t) {
      r.RandomActions(rng);
      r.Step();
      for (int i = 0; i < r.n; ++i) {
        ASSERT_EQ(r.faults[i], kFaultNone)
            << sweep.name << "=" << sweep.values[i] << ": " << DescribeFaults(r.faults[i]);
        ASSERT_GE(r.rewards[i], spec.reward_range.min) << sweep.name << "=" << sweep.values[i];
        ASSERT_LE(r.rewards[i], spec.reward_range.max) << sweep.name << "=" << sweep.values[i];
      }
      for (float x : r.obs) ASSERT_TRUE(std::isfinite(x)) << sweep.name << " step " << t;
    }
  }
}

TEST_P(ConformanceTest, EpisodeTruncatesAtItsLengthAndMustBeReset) {
  auto env = MakeBatchedEnv(GetParam(), {Seeded(1)});
  EXPECT_EQ(env->episode_length(), entry().spec.episode_length);
  Rollout r(*env);
  EXPECT_THROW(r.Step(), InternalError);  // never reset
  env->ResetAll(r.obs.data());
  Rng rng(3);
  // a full default-length episode: only the last step is truncated.
  for (int t = 1; t <= env->episode_length(); ++t) {
    r.RandomActions(rng);
    r.Step();
    ASSERT_EQ(r.truncated[0], t == env->episode_length() ? 1 : 0) << "step " << t;
    if (!entry().spec.can_terminate) ASSERT_EQ(r.terminated[0], 0) << "step " << t;
    ASSERT_EQ(r.faults[0], kFaultNone) << "step " << t << ": " << DescribeFaults(r.faults[0]);
  }
  EXPECT_EQ(env->elapsed_steps(0), env->episode_length());
  EXPECT_THROW(r.Step(), InternalError);
  env->Reset(0, r.obs.data());
  EXPECT_EQ(env->elapsed_steps(0), 0);
  r.Step();
  EXPECT_EQ(r.truncated[0], 0);

  auto short_env = MakeBatchedEnv(GetParam(), {Seeded(1)}, {.episode_length = 3});
  Rollout s(*short_env);
  short_env->ResetAll(s.obs.data());
  for (int t = 1; t <= 3; ++t) {
    s.Step();
    EXPECT_EQ(s.truncated[0], t == 3 ? 1 : 0);
  }
}

TEST_P(ConformanceTest, BrokenStateIsReportedOnlyForThatInstance) {
  auto env = MakeBatchedEnv(GetParam(), {Seeded(1), Seeded(2)});
  Rollout r(*env);
  env->ResetAll(r.obs.data());
  r.Step();
  env->BreakStateForTest(1);
  r.Step();
  EXPECT_EQ(r.faults[0], kFaultNone);
  EXPECT_NE(r.faults[1], kFaultNone);
}

TEST_P(ConformanceTest, UnknownParameterIsAnInputError) {
  EXPECT_THROW(MakeBatchedEnv(GetParam(), {{.seed = 0, .params = {{"no_such_param", 1.0}}}}),
               InputError);
}

INSTANTIATE_TEST_SUITE_P(AllEnvironments, ConformanceTest, testing::ValuesIn(RegisteredEnvNames()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace metapg
