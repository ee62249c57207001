// The Python bridge (python_env.cc) is exact: examples/python_pendulum gives the built-in
// pendulum_v1's episodes to the bit. Spaces, seeds, terminations and every error path.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "metapg/core/error.h"
#include "metapg/core/rng.h"
#include "metapg/env/registry.h"
#include "metapg/env/trajectory_for_test.h"

namespace metapg {
namespace {

const std::string kSource = METAPG_SOURCE_DIR;
const std::string kPendulumBare =
    "python:pendulum:PendulumEnv sys_path=" + kSource + "/examples/python_pendulum";
const std::string kPendulum = kPendulumBare + " mass=1 length=1";
const std::string kTest = "python:python_envs:";
const std::string kPath = " sys_path=" + kSource + "/metapg/env/testdata";

std::string TestEnv(const std::string& factory_and_keywords) {
  return kTest + factory_and_keywords + kPath;
}

using testing_util::Roll;
using testing_util::Trajectory;

TEST(PythonEnvTest, PendulumEqualsBuiltin) {
  std::vector<EnvInstanceConfig> instances = {Seeded(1), Seeded(2, {{"mass", 2.0}}),
                                              Seeded(DeriveSeed({7, 8}), {{"length", 0.4}})};
  const Trajectory builtin = Roll("pendulum_v1", instances, 3, 11);
  const Trajectory python = Roll(kPendulum, instances, 3, 11);
  ASSERT_EQ(builtin.obs.size(), python.obs.size());
  // the same operations in double on the same libm: equal to the bit, which is tighter than
  // the float rounding the issue asks for.
  for (size_t i = 0; i < builtin.obs.size(); ++i) {
    ASSERT_EQ(builtin.obs[i], python.obs[i]) << "obs " << i;
  }
  EXPECT_EQ(builtin.rewards, python.rewards);
  EXPECT_EQ(builtin.faults, python.faults);
  EXPECT_EQ(builtin.truncated, python.truncated);
  EXPECT_NE(std::count(python.faults.begin(), python.faults.end(), kFaultNonFiniteAction), 0);
}

// Discrete actions and terminations: examples/python_cartpole against the built-in
// cartpole_v1, random actions (some invalid indices), each terminated instance reset.
std::vector<float> RollDiscrete(const std::string& name, std::vector<EnvInstanceConfig> instances,
                                int steps, uint64_t action_seed) {
  auto env = MakeBatchedEnv(name, std::move(instances));
  const int n = env->num_instances(), dim = env->obs_dim();
  std::vector<float> obs(n * dim), actions(n), rewards(n);
  std::vector<uint8_t> faults(n), truncated(n), terminated(n);
  Rng rng(action_seed);
  std::vector<float> trace;
  env->ResetAll(obs.data());
  for (int t = 0; t < steps; ++t) {
    for (float& a : actions) {
      a = rng.Bernoulli(0.02) ? 7.0f : static_cast<float>(rng.UniformInt(2));
    }
    env->Step(actions.data(),
              {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()});
    trace.insert(trace.end(), obs.begin(), obs.end());
    for (int i = 0; i < n; ++i) {
      trace.push_back(rewards[i]);
      trace.push_back(faults[i]);
      trace.push_back(terminated[i]);
      trace.push_back(truncated[i]);
      if (terminated[i] || truncated[i]) env->Reset(i, obs.data() + i * dim);
    }
  }
  return trace;
}

TEST(PythonEnvTest, CartpoleEqualsBuiltinWithDiscreteActionsAndTerminations) {
  const std::string name = "python:cartpole:CartPoleEnv sys_path=" + kSource +
                           "/examples/python_cartpole length=0.5 masscart=1 "
                           "return_bounds=0,500";
  const EnvRegistration& e = FindEnv(name);
  EXPECT_EQ(e.spec.action_space, ActionSpace::kDiscrete);
  EXPECT_EQ(e.spec.num_actions, 2);
  EXPECT_TRUE(e.spec.can_terminate);
  EXPECT_EQ(e.spec.episode_length, 500);
  // the names differ: cartpole_v1's parameters are pole_half_length and cart_mass
  std::vector<EnvInstanceConfig> builtin = {Seeded(1), Seeded(2, {{"pole_half_length", 0.25}}),
                                            Seeded(3, {{"cart_mass", 2.0}})};
  std::vector<EnvInstanceConfig> python = {Seeded(1), Seeded(2, {{"length", 0.25}}),
                                           Seeded(3, {{"masscart", 2.0}})};
  const std::vector<float> a = RollDiscrete("cartpole_v1", builtin, 700, 5);
  const std::vector<float> b = RollDiscrete(name, python, 700, 5);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "value " << i;
  // random actions end many episodes early: the termination path was exercised
  int terminations = 0;
  for (size_t step = 0; step < 700; ++step) {
    const size_t row = step * (3 * 4 + 3 * 4);
    for (int inst = 0; inst < 3; ++inst) terminations += a[row + 3 * 4 + inst * 4 + 2] == 1.0f;
  }
  EXPECT_GT(terminations, 10);
}

TEST(PythonEnvTest, SpecComesFromTheEnvironment) {
  const EnvRegistration& e = FindEnv(kPendulum);
  EXPECT_EQ(e.spec.name, kPendulum);
  EXPECT_EQ(e.spec.obs_dim, 3);
  EXPECT_EQ(e.spec.action_dim, 1);
  EXPECT_EQ(e.spec.action_space, ActionSpace::kContinuous);
  EXPECT_EQ(e.spec.episode_length, 200);  // spec.max_episode_steps
  EXPECT_DOUBLE_EQ(e.spec.control_timestep, 0.05);
  EXPECT_TRUE(e.spec.can_terminate);
  // no return_bounds given: reward_range x the time limit
  const double worst = -(M_PI * M_PI + 6.4 + 0.004);
  EXPECT_DOUBLE_EQ(e.spec.return_bounds.min, worst * 200);
  EXPECT_EQ(e.spec.return_bounds.max, 0.0);
  ASSERT_EQ(e.spec.params.size(), 2u);
  EXPECT_TRUE(e.family.sweeps.empty());
  EXPECT_EQ(&FindEnv(kPendulum), &e);  // imported once
}

TEST(PythonEnvTest, KeywordsGiveParametersSweepsAndBounds) {
  const EnvRegistration& e = FindEnv(kPendulumBare +
                                     " g=9.81 mass=0.5,*1,2 return_bounds=-2000,0 "
                                     "terminates=0 episode_length=50");
  EXPECT_EQ(e.spec.episode_length, 50);
  EXPECT_FALSE(e.spec.can_terminate);
  EXPECT_EQ(e.spec.return_bounds.min, -2000.0);
  EXPECT_EQ(e.family.train.at("g"), 9.81);
  EXPECT_EQ(e.family.train.at("mass"), 1.0);
  ASSERT_EQ(e.family.sweeps.size(), 1u);
  EXPECT_EQ(e.family.sweeps[0].values, (std::vector<double>{0.5, 1, 2}));
  // g reaches the factory: a stronger gravity swings the pendulum faster from rest.
  auto weak = MakeBatchedEnv(kPendulum + " g=1", {Seeded(5)});
  auto strong = MakeBatchedEnv(kPendulum + " g=30", {Seeded(5)});
  float obs_weak[3], obs_strong[3], action = 0, reward;
  uint8_t fault, truncated, terminated;
  weak->ResetAll(obs_weak);
  strong->ResetAll(obs_strong);
  weak->Step(&action, {obs_weak, &reward, &fault, &truncated, &terminated});
  strong->Step(&action, {obs_strong, &reward, &fault, &truncated, &terminated});
  EXPECT_LT(std::abs(obs_weak[2]), std::abs(obs_strong[2]));
}

// Steps one instance of `name` with `action` until `steps`; returns the last outputs.
struct Last {
  std::vector<float> obs;
  float reward = 0;
  uint8_t fault = 0, truncated = 0, terminated = 0;
};
Last StepN(BatchedEnv& env, std::vector<float> action, int steps) {
  Last last;
  last.obs.resize(env.obs_dim());
  for (int s = 0; s < steps; ++s) {
    env.Step(action.data(),
             {last.obs.data(), &last.reward, &last.fault, &last.truncated, &last.terminated});
  }
  return last;
}

TEST(PythonEnvTest, BoxActionsAreMappedOntoTheBoundsAndClipped) {
  auto env = MakeBatchedEnv(TestEnv("counter"), {Seeded(0)});
  EXPECT_EQ(env->action_dim(), 2);
  std::vector<float> obs(1);
  env->Reset(0, obs.data());
  // the reward is the second component, whose box is [0, 10]
  EXPECT_EQ(StepN(*env, {0.0f, 0.5f}, 1).reward, 7.5f);
  EXPECT_EQ(StepN(*env, {0.0f, -1.0f}, 1).reward, 0.0f);
  EXPECT_EQ(StepN(*env, {0.0f, 3.0f}, 1).reward, 10.0f);
  const Last nan = StepN(*env, {0.0f, NAN}, 1);
  EXPECT_EQ(nan.reward, 5.0f);
  EXPECT_EQ(nan.fault, kFaultNonFiniteAction);
  EXPECT_EQ(nan.obs[0], 4.0f);
}

TEST(PythonEnvTest, DiscreteSpacesGiveDiscreteActionsFromTheirStart) {
  const EnvRegistration& e = FindEnv(TestEnv("Choice"));
  EXPECT_EQ(e.spec.action_space, ActionSpace::kDiscrete);
  EXPECT_EQ(e.spec.num_actions, 3);
  auto env = MakeBatchedEnv(TestEnv("Choice"), {Seeded(0)});
  std::vector<float> obs(2);
  env->Reset(0, obs.data());
  const Last last = StepN(*env, {2.0f}, 1);  // index 2 of a space starting at 1: action 3
  EXPECT_EQ(last.fault, kFaultNone);
  EXPECT_EQ(last.reward, 3.0f);
  EXPECT_EQ(last.obs, (std::vector<float>{3.0f, -3.0f}));
  EXPECT_EQ(StepN(*env, {5.0f}, 1).fault, kFaultBadActionIndex);
}

TEST(PythonEnvTest, TerminatedEndsTheEpisodeAndTruncatedIsTheTimeLimit) {
  auto env = MakeBatchedEnv(TestEnv("counter terminate_at=3"), {Seeded(0)});
  std::vector<float> obs(1);
  env->Reset(0, obs.data());
  EXPECT_EQ(StepN(*env, {0, 0}, 2).terminated, 0);
  const Last third = StepN(*env, {0, 0}, 1);
  EXPECT_EQ(third.terminated, 1);
  EXPECT_EQ(third.truncated, 0);
  EXPECT_TRUE(env->is_terminated(0));
  // truncated at the env's own limit (spec.max_episode_steps 10) is metapg's truncation
  auto limit = MakeBatchedEnv(TestEnv("counter truncate_at=10"), {Seeded(0)});
  limit->Reset(0, obs.data());
  const Last tenth = StepN(*limit, {0, 0}, 10);
  EXPECT_EQ(tenth.truncated, 1);
  EXPECT_EQ(tenth.terminated, 0);
  EXPECT_EQ(tenth.fault, kFaultNone);
  // a task named as never terminating that does is a fault, not a silent end
  auto liar = MakeBatchedEnv(TestEnv("counter terminate_at=2 terminates=0"), {Seeded(0)});
  liar->Reset(0, obs.data());
  EXPECT_EQ(StepN(*liar, {0, 0}, 2).fault, kFaultEnvError);
}

TEST(PythonEnvTest, AnExceptionInStepFaultsThatInstanceWithTheTracebacksLastLine) {
  auto env = MakeBatchedEnv(TestEnv("counter fail_at=3"), {Seeded(0), Seeded(1)});
  std::vector<float> obs(2), actions(4, 0.0f), rewards(2);
  std::vector<uint8_t> faults(2), truncated(2), terminated(2);
  const StepOutput out{obs.data(), rewards.data(), faults.data(), truncated.data(),
                       terminated.data()};
  env->ResetAll(obs.data());
  env->Step(actions.data(), out);
  env->Step(actions.data(), out);
  EXPECT_EQ(faults[0], kFaultNone);
  env->Step(actions.data(), out);
  EXPECT_EQ(faults[0], kFaultEnvError);
  const std::string described = DescribeFaults(faults[0]);
  EXPECT_NE(described.find("step: ZeroDivisionError: the counter broke at step 3)"),
            std::string::npos)
      << described;
  EXPECT_EQ(described.find('\n'), std::string::npos) << described;
  // the batch goes on: the instance reports the fault until it is reset
  env->Step(actions.data(), out);
  EXPECT_EQ(faults[1], kFaultEnvError);
  env->Reset(1, obs.data() + 1);
  env->Step(actions.data(), out);
  EXPECT_EQ(faults[1], kFaultNone);
}

TEST(PythonEnvTest, NonFiniteObservationsAndEarlyTruncationsAreFaults) {
  auto nan = MakeBatchedEnv(TestEnv("counter nan_at=2"), {Seeded(0)});
  std::vector<float> obs(1);
  nan->Reset(0, obs.data());
  EXPECT_EQ(StepN(*nan, {0, 0}, 1).fault, kFaultNone);
  EXPECT_EQ(StepN(*nan, {0, 0}, 1).fault, kFaultNonFiniteState);
  auto early = MakeBatchedEnv(TestEnv("counter truncate_at=4"), {Seeded(0)});
  early->Reset(0, obs.data());
  const Last fourth = StepN(*early, {0, 0}, 4);
  EXPECT_EQ(fourth.fault, kFaultEnvError);
  EXPECT_NE(DescribeFaults(fourth.fault).find("truncated its episode at step 4"),
            std::string::npos);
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

TEST(PythonEnvTest, BadInputIsAOneLineErrorAtLoad) {
  ExpectError("python:no_such_module:make",
              {"cannot import module 'no_such_module'", "ModuleNotFoundError", "PYTHONPATH"});
  ExpectError(TestEnv("nothing"), {"module 'python_envs' has no attribute 'nothing'"});
  ExpectError(TestEnv("factory_fails"),
              {"python_envs:factory_fails", "RuntimeError: no such robot"});
  ExpectError(TestEnv("NoSpaces"), {"no observation_space or action_space"});
  ExpectError(TestEnv("UnboundedBox"), {"bounds must be finite"});
  ExpectError(TestEnv("NoBounds"), {"no fitness bounds", "return_bounds=LO,HI"});
  EXPECT_EQ(FindEnv(TestEnv("NoBounds return_bounds=0,10")).spec.return_bounds.max, 10.0);
  ExpectError(TestEnv("NoLimit"), {"no time limit", "episode_length=N"});
  ExpectError(TestEnv("counter unknown_keyword=1"),
              {"unexpected keyword argument 'unknown_keyword'"});
  ExpectError(TestEnv("breaks_at_mass mass=1,*2,10"),
              {"mass=10", "ValueError: mass 10 is too heavy"});
  // reward_range (1, 1) gives no usable bounds
  ExpectError("python:cartpole:CartPoleEnv sys_path=" + kSource + "/examples/python_cartpole",
              {"no fitness bounds", "(1.0, 1.0)"});
  ExpectError("python:python_envs:counter sys_path=/no/such/dir",
              {"'/no/such/dir' does not exist"});
}

TEST(PythonEnvTest, AFactoryThatFailsForOneInstanceIsAnInputErrorAndLeavesNoObjects) {
  // mass 10 is in no sweep, so only the batch meets it; the first instance was made already
  try {
    MakeBatchedEnv(TestEnv("breaks_at_mass mass=1"), {Seeded(0), Seeded(1, {{"mass", 10.0}})});
    ADD_FAILURE() << "the batch was made";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ValueError: mass 10 is too heavy"), std::string::npos)
        << e.what();
  }
  // the interpreter is still usable
  EXPECT_EQ(MakeBatchedEnv(TestEnv("breaks_at_mass mass=1"), {Seeded(0)})->obs_dim(), 1);
}

}  // namespace
}  // namespace metapg
