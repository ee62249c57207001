#pragma once

// A whole evolution in about a second (tiny networks, 50-step Pendulum, 4 + 4 individuals),
// run in-process into a temporary store: the report's tests read what a real run writes.

#include <memory>
#include <string>
#include <utility>

#include "metapg/config/experiment_config.h"
#include "metapg/report/run_environment.h"
#include "metapg/search/evolution.h"
#include "metapg/search/job_runner.h"
#include "metapg/search/tiny_experiment_for_test.h"
#include "metapg/store/experiment_store.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {

class TinyRunForTest {
 public:
  // TinyGenomeExperimentConfig() for a run with [genome] settings
  TinyRunForTest() : TinyRunForTest(TinyExperimentConfig()) {}
  explicit TinyRunForTest(ExperimentConfig config) : config_(std::move(config)) {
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
