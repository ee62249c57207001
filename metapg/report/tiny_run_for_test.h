#pragma once

// A whole evolution in about a second (tiny networks, 50-step Pendulum, 4 + 4 individuals),
// run in-process into a temporary store: the report's tests read what a real run writes.

#include <memory>
#include <string>

#include "metapg/config/experiment_config.h"
#include "metapg/report/run_environment.h"
#include "metapg/search/evolution.h"
#include "metapg/search/job_runner.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {

inline ExperimentConfig TinyReportConfig() {
  return ParseExperimentConfig(R"(
[experiment]
env = "pendulum_v1"
preset = "quick"
population = 4
offspring = 4
generations = 2
validation_seeds = [100, 101]
[training]
"env.episode_length" = 50
"train.episodes" = 3
"train.min_replay" = 64
"learner.batch" = 16
"agent.hidden" = [8, 8]
"eval.episodes" = 2
"seeds" = [0, 1]
"early_stop.enabled" = false
)",
                               "tiny.toml");
}

class TinyRunForTest {
 public:
  TinyRunForTest() : config_(TinyReportConfig()) {
    store_ = ExperimentStore::Open(dir_.File("experiment.db"));
    store_->SetMeta("config", ResolvedConfigToml(config_));
    store_->SetMeta("config_hash", ConfigHash(config_));
    RecordRunEnvironment(*store_);
    InProcessRunner runner(config_);
    Evolution evolution(config_, *store_, runner);
    evolution.Run();
  }
  ExperimentStore& store() { return *store_; }
  const ExperimentConfig& config() const { return config_; }
  std::string File(const std::string& name) const { return dir_.File(name); }

 private:
  TempDirForTest dir_;
  ExperimentConfig config_;
  std::unique_ptr<ExperimentStore> store_;
};

}  // namespace metapg
