#include "metapg/search/evaluate_job.h"

#include <gtest/gtest.h>

#include <vector>

#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

// A job reports its training's progress as a fraction of the records its seeds write: training
// episodes, or on the on-policy family rollout iterations (issue 24); it reaches 1 at the end.
std::vector<double> Progress(const std::string& toml, const std::string& warm_start) {
  const ExperimentConfig config = ParseExperimentConfig(toml, "job.toml");
  Job job;
  job.functional_hash = "test";
  const std::string graph = GraphToJson(WarmStart(warm_start, /*max_size=*/0));
  std::vector<double> fractions;
  EvaluateJob(config, job, graph, 1, [&](double f) { fractions.push_back(f); });
  return fractions;
}

TEST(EvaluateJobTest, ProgressCountsRolloutIterationsOnTheOnPolicyFamily) {
  const std::vector<double> on_policy = Progress(
      "[experiment]\nenv = \"cartpole_v1\"\npreset = \"quick\"\nwarm_start = \"ppo\"\n"
      "[training]\nseeds = [0, 1]\n\"train.family\" = \"on_policy\"\n"
      "\"rollout.total_steps\" = 1536\n\"eval.episodes\" = 1\n\"eval.sweeps\" = false\n"
      "\"early_stop.enabled\" = false\n",
      "ppo");
  // 3 iterations of 4 x 128 steps on each of 2 seeds
  ASSERT_EQ(on_policy.size(), 6u);
  for (size_t i = 0; i < on_policy.size(); ++i) {
    EXPECT_DOUBLE_EQ(on_policy[i], (i + 1) / 6.0);
  }
  const std::vector<double> off_policy = Progress(
      "[experiment]\nenv = \"pendulum\"\npreset = \"quick\"\n"
      "[training]\nseeds = [0]\n\"train.episodes\" = 2\n\"env.episode_length\" = 20\n"
      "\"train.min_replay\" = 16\n\"learner.batch\" = 8\n\"agent.hidden\" = [8, 8]\n"
      "\"eval.episodes\" = 1\n\"eval.sweeps\" = false\n\"early_stop.enabled\" = false\n",
      "sac");
  EXPECT_EQ(off_policy, (std::vector<double>{0.5, 1.0}));
}

}  // namespace
}  // namespace metapg
