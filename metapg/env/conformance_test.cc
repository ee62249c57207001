// The conformance suite every registered environment must pass, parameterized over the
// registry (as OpenSpiel's basic_tests do for games). Rollouts are short: the suite checks
// behaviour, not learning.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <utility>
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
  // Steps, then resets every instance whose episode just terminated (its obs row becomes the
  // new episode's first), so that a task that terminates can be stepped on.
  void StepResettingTerminated() {
    Step();
    for (int i = 0; i < n; ++i) {
      EXPECT_LE(terminated[i], 1) << "instance " << i;
      if (terminated[i] == 1) {
        EXPECT_TRUE(env.spec().can_terminate) << "instance " << i;
        env.Reset(i, obs.data() + static_cast<size_t>(i) * env.obs_dim());
      }
    }
  }
  // Continuous tasks: uniform in [-scale, scale]. Discrete ones: a uniform action index.
  void RandomActions(Rng& rng, double scale = 1.0) {
    if (env.spec().action_space == ActionSpace::kDiscrete) {
      for (float& a : actions) a = static_cast<float>(rng.UniformInt(env.spec().num_actions));
      return;
    }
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
    r.StepResettingTerminated();
    trace.insert(trace.end(), r.obs.begin(), r.obs.end());
    trace.insert(trace.end(), r.rewards.begin(), r.rewards.end());
  }
  return trace;
}

// Continuous tasks: values outside [-1, 1] act as the nearest bound, NaN as 0 (reported).
void CheckContinuousActionsAreClipped(const std::string& name) {
  auto make = [&] { return MakeBatchedEnv(name, {Seeded(1), Seeded(2)}); };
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

// Discrete tasks: a bad index acts as action 0 and is reported; every good one is clean.
void CheckDiscreteBadIndicesActAsZero(const std::string& name) {
  const EnvSpec& spec = FindEnv(name).spec;
  const float n = static_cast<float>(spec.num_actions);
  // one bad value per instance; the reference batch steps action 0 throughout.
  const std::vector<float> bad = {n, -1.0f, 0.5f, 1e30f, std::nanf(""), -INFINITY};
  std::vector<EnvInstanceConfig> instances;
  for (size_t i = 0; i < bad.size(); ++i) instances.push_back(Seeded(20 + i));
  auto faulty = MakeBatchedEnv(name, instances);
  auto reference = MakeBatchedEnv(name, instances);
  Rollout rf(*faulty), rr(*reference);
  faulty->ResetAll(rf.obs.data());
  reference->ResetAll(rr.obs.data());
  ASSERT_EQ(rf.obs, rr.obs);
  for (int t = 0; t < 5; ++t) {
    rf.actions = bad;
    std::fill(rr.actions.begin(), rr.actions.end(), 0.0f);
    rf.StepResettingTerminated();
    rr.StepResettingTerminated();
    EXPECT_EQ(rf.obs, rr.obs) << "step " << t;
    EXPECT_EQ(rf.rewards, rr.rewards) << "step " << t;
    EXPECT_EQ(rf.terminated, rr.terminated) << "step " << t;
    for (size_t i = 0; i < bad.size(); ++i) {
      const uint8_t expected = std::isfinite(bad[i]) ? kFaultBadActionIndex : kFaultNonFiniteAction;
      EXPECT_EQ(rf.faults[i], expected) << "action " << bad[i];
      EXPECT_EQ(rr.faults[i], kFaultNone);
    }
  }
  // every index in [0, n) is a clean action, and they do not all give the same step.
  std::vector<EnvInstanceConfig> same(spec.num_actions, Seeded(30));
  auto each = MakeBatchedEnv(name, same);
  Rollout re(*each);
  each->ResetAll(re.obs.data());
  for (int a = 0; a < spec.num_actions; ++a) re.actions[a] = static_cast<float>(a);
  re.Step();
  for (int a = 0; a < spec.num_actions; ++a) EXPECT_EQ(re.faults[a], kFaultNone) << a;
  const int od = each->obs_dim();
  EXPECT_FALSE(std::equal(re.obs.begin(), re.obs.begin() + od, re.obs.end() - od))
      << "action 0 and action n-1 give the same next observation";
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
  if (spec.action_space == ActionSpace::kDiscrete) {
    EXPECT_EQ(spec.action_dim, 1);
    EXPECT_GE(spec.num_actions, 2);
  } else {
    EXPECT_EQ(spec.num_actions, 0);
  }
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
    r.StepResettingTerminated();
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
        s.StepResettingTerminated();
      }
      for (int k = 0; k < od; ++k) {
        ASSERT_EQ(s.obs[k], batch_obs[t][i * od + k]) << "instance " << i << " step " << t;
      }
    }
  }
}

TEST_P(ConformanceTest, ActionsOutsideTheSpaceAreHandledAndReported) {
  if (entry().spec.action_space == ActionSpace::kDiscrete) {
    CheckDiscreteBadIndicesActAsZero(GetParam());
  } else {
    CheckContinuousActionsAreClipped(GetParam());
  }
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
      r.StepResettingTerminated();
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
  const EnvSpec& spec = entry().spec;
  auto env = MakeBatchedEnv(GetParam(), {Seeded(1)});
  EXPECT_EQ(env->episode_length(), spec.episode_length);
  Rollout r(*env);
  EXPECT_THROW(r.Step(), InternalError);  // never reset
  env->ResetAll(r.obs.data());
  Rng rng(3);
  // default-length episodes under random actions: each ends exactly once, by a truncation
  // on its last step or (a task that can terminate) by a termination; after either the
  // instance must be reset. A task that never terminates gives one full episode.
  int truncations = 0, terminations = 0;
  for (int episode = 0; episode < 20 && truncations == 0; ++episode) {
    if (episode > 0) {
      env->Reset(0, r.obs.data());
      EXPECT_EQ(env->elapsed_steps(0), 0);
      EXPECT_FALSE(env->is_terminated(0));
    }
    for (int t = 1; t <= env->episode_length(); ++t) {
      r.RandomActions(rng);
      r.Step();
      ASSERT_EQ(r.truncated[0], t == env->episode_length() ? 1 : 0) << "step " << t;
      ASSERT_LE(r.terminated[0], spec.can_terminate ? 1 : 0) << "step " << t;
      ASSERT_EQ(r.faults[0], kFaultNone) << "step " << t << ": " << DescribeFaults(r.faults[0]);
      EXPECT_EQ(env->elapsed_steps(0), t);
      EXPECT_EQ(env->is_terminated(0), r.terminated[0] == 1);
      if (r.terminated[0] || r.truncated[0]) {
        terminations += r.terminated[0];
        truncations += r.truncated[0];
        EXPECT_THROW(r.Step(), InternalError) << "stepped past the episode's end";
        break;
      }
    }
  }
  EXPECT_GE(truncations + terminations, 1);
  if (!spec.can_terminate) {
    EXPECT_EQ(truncations, 1);
  }
  env->Reset(0, r.obs.data());
  EXPECT_EQ(env->elapsed_steps(0), 0);
  r.Step();
  EXPECT_EQ(r.truncated[0], 0);

  // a task that can terminate needs the terminated buffer.
  if (spec.can_terminate) {
    env->Reset(0, r.obs.data());
    EXPECT_THROW(env->Step(r.actions.data(), {r.obs.data(), r.rewards.data(), r.faults.data(),
                                              r.truncated.data(), /*terminated=*/nullptr}),
                 InternalError);
    EXPECT_EQ(env->elapsed_steps(0), 0) << "a refused step must change nothing";
  }

  // no task here terminates within 3 steps of a reset under action 0.
  auto short_env = MakeBatchedEnv(GetParam(), {Seeded(1)}, {.episode_length = 3});
  Rollout s(*short_env);
  short_env->ResetAll(s.obs.data());
  for (int t = 1; t <= 3; ++t) {
    s.Step();
    EXPECT_EQ(s.truncated[0], t == 3 ? 1 : 0);
    EXPECT_EQ(s.terminated[0], 0);
  }
  EXPECT_THROW(s.Step(), InternalError);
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

#ifdef METAPG_PENDULUM_PLUGIN
// Tasks from outside pass the same suite: the example plugins and Python envs (examples/).
const std::vector<std::pair<std::string, std::string>>& ExternalTasks() {
  static const std::vector<std::pair<std::string, std::string>> tasks = {
      {"pendulum_plugin", std::string("plugin:") + METAPG_PENDULUM_PLUGIN},
      {"reacher_plugin", std::string("plugin:") + METAPG_REACHER_PLUGIN},
      {"python_pendulum", "python:pendulum:PendulumEnv sys_path=" METAPG_SOURCE_DIR
                          "/examples/python_pendulum mass=0.5,*1,2 length=*1,2"},
      {"python_cartpole", "python:cartpole:CartPoleEnv sys_path=" METAPG_SOURCE_DIR
                          "/examples/python_cartpole length=*0.5,1 return_bounds=0,500"},
  };
  return tasks;
}

std::vector<std::string> ExternalTaskNames() {
  std::vector<std::string> names;
  for (const auto& [label, name] : ExternalTasks()) names.push_back(name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(External, ConformanceTest, testing::ValuesIn(ExternalTaskNames()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return ExternalTasks().at(info.index).first;
                         });
#endif

}  // namespace
}  // namespace metapg
