#include "metapg/search/algorithm_source.h"

#include <gtest/gtest.h>

#include "metapg/graph/graph_file.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/rl/task_inputs.h"

namespace metapg {
namespace {

ExperimentConfig Config(const std::string& env, const std::string& family) {
  return ParseExperimentConfig(
      "[experiment]\nenv = \"" + env + "\"\n[training]\n\"train.family\" = \"" + family + "\"\n",
      env + ".toml");
}

// The paper's baseline stays SAC; a discrete task and the on-policy family get one that trains
// there (sac is refused on discrete actions, and PPO is the on-policy family's warm start).
TEST(AlgorithmSourceTest, TheBaselineFollowsTheTaskAndTheFamily) {
  EXPECT_EQ(BaselineAlgorithm(Config("pendulum", "off_policy")), "sac");
  EXPECT_EQ(BaselineAlgorithm(Config("cartpole_v1", "off_policy")), "sac_discrete");
  EXPECT_EQ(BaselineAlgorithm(Config("cartpole_v1", "on_policy")), "ppo");
  EXPECT_EQ(BaselineAlgorithm(Config("pendulum", "on_policy")), "ppo_continuous");
  for (const char* env : {"pendulum", "cartpole_v1"}) {
    for (const char* family : {"off_policy", "on_policy"}) {
      const ExperimentConfig c = Config(env, family);
      const Algorithm baseline = ResolveAlgorithm(BaselineAlgorithm(c));
      // it trains there: the task and the family offer every input it reads
      EXPECT_NO_THROW(CheckInputsOffered(GraphFromJson(baseline.graph_json, baseline.name),
                                         TaskGraphInputs(c.env, c.training.train.trainer),
                                         baseline.name, c.env))
          << env << " " << family;
    }
  }
}

}  // namespace
}  // namespace metapg
