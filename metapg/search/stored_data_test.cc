#include "metapg/search/stored_data.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "metapg/config/experiment_config.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {
namespace {

// The stored config with every line naming `key` taken out, as a store written before the
// setting existed holds it.
std::string Without(const std::string& text, const std::string& key) {
  std::string out;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    if (line.find("\"" + key + "\"") == std::string::npos) out += line + "\n";
    begin = end + 1;
  }
  return out;
}

// issue 24: a continuous on-policy run stored before the Gaussian head and normalization
// resumes on the head and without the normalization it trained with, and today's config then
// differs from it by those keys; a run that stored them keeps what it stored.
TEST(StoredDataTest, ARunStoredBeforeTheContinuousPpoDefaultsKeepsItsHead) {
  const ExperimentConfig today = ParseExperimentConfig(
      "[experiment]\nenv = \"pendulum_v1\"\n[training]\n\"train.family\" = \"on_policy\"\n",
      "ppo.toml");
  ASSERT_EQ(today.training.train.on_policy.policy_head, PolicyHead::kGaussian);
  const std::string resolved = ResolvedConfigToml(today);
  TempDirForTest dir;
  {
    std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(dir.File("now.db"));
    store->SetMeta("config", resolved);
    const ExperimentConfig loaded = LoadStoredConfig(*store);
    EXPECT_EQ(loaded.training.train.on_policy.policy_head, PolicyHead::kGaussian);
    EXPECT_TRUE(loaded.training.train.on_policy.normalize_rewards);
    EXPECT_TRUE(ConfigDifferences(loaded, today).empty());
  }
  std::string old = resolved;
  for (const char* key :
       {"rollout.policy_head", "rollout.normalize_observations", "rollout.normalize_rewards"}) {
    old = Without(old, key);
  }
  ASSERT_EQ(old.find("rollout.policy_head"), std::string::npos);
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(dir.File("old.db"));
  store->SetMeta("config", old);
  const ExperimentConfig loaded = LoadStoredConfig(*store);
  EXPECT_EQ(loaded.training.train.on_policy.policy_head, PolicyHead::kTanhGaussian);
  EXPECT_FALSE(loaded.training.train.on_policy.normalize_observations);
  EXPECT_FALSE(loaded.training.train.on_policy.normalize_rewards);
  EXPECT_EQ(
      ConfigDifferences(loaded, today),
      (std::vector<std::string>{"training.rollout.policy_head: \"tanh_gaussian\" -> \"gaussian\"",
                                "training.rollout.normalize_observations: false -> true",
                                "training.rollout.normalize_rewards: false -> true"}));
}

}  // namespace
}  // namespace metapg
