#include "metapg/env/mujoco_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "metapg/env/registry.h"

namespace metapg {
namespace {

MujocoEnv& AsMujoco(BatchedEnv& env) { return dynamic_cast<MujocoEnv&>(env); }

struct One {
  float obs[24];
  float reward;
  uint8_t fault;
  uint8_t truncated;
  StepOutput out() { return {obs, &reward, &fault, &truncated}; }
};

// dm_control legacy_step ends a step with mj_step1, not mj_forward (mj_forward would also
// re-solve the constraints and change the next step slightly); we must match it exactly.
TEST(MujocoEnvTest, StepEqualsPlainMjStepsFollowedByStep1) {
  for (const char* name : {"cartpole_swingup", "walker_walk"}) {
    auto env = MakeBatchedEnv(name, {Seeded(8)});
    One one;
    env->Reset(0, one.obs);
    const mjModel* m = AsMujoco(*env).model(0);
    mjData* shadow = mj_makeData(m);
    mj_copyData(shadow, m, AsMujoco(*env).data(0));
    const int substeps =
        static_cast<int>(std::lround(env->spec().control_timestep / m->opt.timestep));
    const float action[6] = {0.3f, -0.2f, 0.9f, -0.6f, 0.1f, 0.0f};
    for (int t = 0; t < 10; ++t) {
      env->Step(action, one.out());
      for (int j = 0; j < m->nu; ++j) shadow->ctrl[j] = action[j];
      for (int k = 0; k < substeps; ++k) mj_step(m, shadow);
      mj_step1(m, shadow);
      const mjData* d = AsMujoco(*env).data(0);
      for (int k = 0; k < m->nq; ++k) ASSERT_EQ(d->qpos[k], shadow->qpos[k]) << name << t;
      for (int k = 0; k < m->nv; ++k) ASSERT_EQ(d->qvel[k], shadow->qvel[k]) << name << t;
      for (int k = 0; k < 9 * m->nbody; ++k) ASSERT_EQ(d->xmat[k], shadow->xmat[k]) << name;
    }
    mj_deleteData(shadow);
  }
}

TEST(MujocoEnvTest, HugeVelocityIsReportedThoughMujocoResetsTheSimulation) {
  auto env = MakeBatchedEnv("cartpole_swingup", {Seeded(1)});
  One one;
  env->Reset(0, one.obs);
  const float action = 0.0f;
  env->Step(&action, one.out());
  ASSERT_EQ(one.fault, kFaultNone);
  AsMujoco(*env).mutable_data_for_test(0)->qvel[1] = 1e20;
  env->Step(&action, one.out());
  EXPECT_TRUE(one.fault & kFaultBadQvel) << DescribeFaults(one.fault);
  // MuJoCo's silent reset put the pole upright at qpos0: without the report this step would
  // look like a fine swing-up.
  EXPECT_NEAR(one.obs[1], 1.0f, 1e-6);
  EXPECT_GT(one.reward, 0.9f);
  // counters are per step: the next clean step reports nothing.
  env->Step(&action, one.out());
  EXPECT_EQ(one.fault, kFaultNone);
}

TEST(MujocoEnvTest, NanPositionIsReportedAsBadQpos) {
  auto env = MakeBatchedEnv("cartpole_swingup", {Seeded(1), Seeded(2)});
  float obs[10], rewards[2];
  uint8_t faults[2], truncated[2];
  env->ResetAll(obs);
  AsMujoco(*env).mutable_data_for_test(1)->qpos[0] = std::numeric_limits<double>::quiet_NaN();
  const float actions[2] = {0.0f, 0.0f};
  env->Step(actions, {obs, rewards, faults, truncated});
  EXPECT_EQ(faults[0], kFaultNone);
  EXPECT_TRUE(faults[1] & kFaultBadQpos) << DescribeFaults(faults[1]);
}

TEST(MujocoEnvTest, WalkerBlowUpIsReported) {
  auto env = MakeBatchedEnv("walker_walk", {Seeded(1)});
  One one;
  env->Reset(0, one.obs);
  // below MuJoCo's 1e10 "bad value" bound, so only the acceleration it causes is caught.
  AsMujoco(*env).mutable_data_for_test(0)->qvel[3] = 1e9;
  const float zeros[6] = {};
  env->Step(zeros, one.out());
  EXPECT_TRUE(one.fault & (kFaultBadQvel | kFaultBadQacc | kFaultNonFiniteState))
      << DescribeFaults(one.fault);
  for (float x : one.obs) EXPECT_TRUE(std::isfinite(x));
}

TEST(MujocoEnvTest, EqualParametersShareOneModel) {
  auto env = MakeBatchedEnv("walker_walk", {Seeded(0, {{"thigh_length", 0.3}}), Seeded(1),
                                            Seeded(2, {{"thigh_length", 0.3}}), Seeded(3)});
  EXPECT_EQ(AsMujoco(*env).num_models(), 2);
  EXPECT_EQ(AsMujoco(*env).model(0), AsMujoco(*env).model(2));
  EXPECT_NE(AsMujoco(*env).model(0), AsMujoco(*env).model(1));
  EXPECT_NE(AsMujoco(*env).data(0), AsMujoco(*env).data(2));
}

}  // namespace
}  // namespace metapg
