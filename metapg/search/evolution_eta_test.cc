#include "metapg/search/evolution_eta.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "metapg/config/experiment_config.h"
#include "metapg/search/evolution.h"

namespace metapg {
namespace {

TEST(JobPaceTest, TimesAJobBetweenTheChangesOfItsReportedFraction) {
  JobPace pace;
  pace.Observe({{7, 0.0}}, 0.0);
  EXPECT_LT(pace.SecondsPerJob(), 0);
  pace.Observe({{7, 0.1}}, 10.0);  // the first heartbeat seen: the clock starts here
  EXPECT_LT(pace.SecondsPerJob(), 0);
  pace.Observe({{7, 0.1}}, 20.0);
  pace.Observe({{7, 0.3}}, 30.0);
  EXPECT_DOUBLE_EQ(pace.SecondsPerJob(), 100.0);  // 0.2 of the job in 20 s
  pace.Observe({{7, 0.3}}, 35.0);                 // no news: same pace
  EXPECT_DOUBLE_EQ(pace.SecondsPerJob(), 100.0);
  pace.Observe({}, 40.0);  // finished: its cost now comes from the store
  EXPECT_LT(pace.SecondsPerJob(), 0);
}

TEST(FormatEtaTest, PrintsTheTwoLargestUnitsForPeople) {
  EXPECT_EQ(FormatEta(-1), "?");
  EXPECT_EQ(FormatEta(std::nan("")), "?");
  EXPECT_EQ(FormatEta(HUGE_VAL), "?");
  EXPECT_EQ(FormatEta(0), "0 s");
  EXPECT_EQ(FormatEta(45.9), "45 s");  // truncated, as the elapsed seconds are
  EXPECT_EQ(FormatEta(59.99), "59 s");
  EXPECT_EQ(FormatEta(60), "1 min 0 s");
  EXPECT_EQ(FormatEta(725), "12 min 5 s");
  EXPECT_EQ(FormatEta(3599), "59 min 59 s");
  EXPECT_EQ(FormatEta(3600), "1 h 0 min");
  EXPECT_EQ(FormatEta(3 * 3600 + 20 * 60 + 59), "3 h 20 min");
  EXPECT_EQ(FormatEta(86399), "23 h 59 min");
  EXPECT_EQ(FormatEta(86400), "1 d 0 h");
  // the paper-scale run on 2 cores in f32 that printed "ETA 76978808s"
  EXPECT_EQ(FormatEta(76978808), "890 d 23 h");
  EXPECT_EQ(FormatEta(891 * 86400.0 + 4 * 3600), "891 d 4 h");
  EXPECT_EQ(FormatEta(1e300), "11574074074 d 1 h");  // capped at 1e15 s, no overflow
}

TEST(LongRunNoteTest, OnlyPastADayWithTheCoreHoursAndTheClusterGuide) {
  EXPECT_EQ(LongRunNote(-1, 2), "");
  EXPECT_EQ(LongRunNote(86400, 2), "");  // a day is not past a day
  const std::string note = LongRunNote(86400 * 10.0, 2);
  EXPECT_NE(note.find("480 core-hours"), std::string::npos) << note;
  EXPECT_NE(note.find("ETA 10 d 0 h on 2 cores"), std::string::npos) << note;
  EXPECT_NE(note.find("docs/CLUSTER.md"), std::string::npos) << note;
  EXPECT_EQ(note.find('\n'), std::string::npos) << "one line";
  EXPECT_NE(LongRunNote(86401, 1).find("24 core-hours more (ETA 1 d 0 h on 1 core)"),
            std::string::npos);
}

TEST(EvolutionEtaTest, UnknownUntilAJobHasACost) {
  EtaInputs in;
  in.offspring = 10;
  in.offspring_batches_left = 3;
  in.running_fractions = {0.0};
  EXPECT_LT(EstimateSecondsLeft(in), 0);
}

TEST(EvolutionEtaTest, GenerationZeroFollowsTheWarmStartsProgress) {
  // the warm start alone on 2 cores, its 3 seeds spread over both; 30% done at 100 s a job
  EtaInputs in;
  in.running_fractions = {0.3};
  in.running_job_seconds = 100;
  in.train_seeds = 3;
  in.validation_seeds = 3;
  in.cores = 2;
  EXPECT_NEAR(EstimateSecondsLeft(in), 70.0, 1e-9);
  // then 4 generations of 10 children, all new so far: 40 jobs of 200 core-seconds, 2 cores
  in.offspring = 10;
  in.offspring_batches_left = 4;
  EXPECT_NEAR(EstimateSecondsLeft(in), 70.0 + 4 * 10 * 200 / 2.0, 1e-9);
}

TEST(EvolutionEtaTest, LaterGenerationsCountTheirNewJobsAtTheMeasuredCost) {
  EtaInputs in;
  in.offspring = 100;
  in.offspring_batches_left = 3;
  in.validation_jobs = 17;
  in.queued = 20;
  in.running_fractions = {0.5, 0.5};
  in.children = 200;  // 25% cache hits, 15% invalid: 60 new jobs a generation
  in.cache_hits = 50;
  in.invalid = 30;
  in.train_job_core_seconds = 10;
  in.train_seeds = 3;
  in.validation_seeds = 2;  // a validation job: 2/3 of a training job until one is measured
  in.cores = 2;
  const double current = 21 * 10 / 2.0;
  const double generations = 3 * 60 * 10 / 2.0;
  const double validation = 17 * (10 * 2.0 / 3) / 2.0;
  EXPECT_NEAR(EstimateSecondsLeft(in), current + generations + validation, 1e-9);
  in.validation_job_core_seconds = 30;
  EXPECT_NEAR(EstimateSecondsLeft(in), current + generations + 17 * 30 / 2.0, 1e-9);
  // validating: only the validation jobs left
  in.validating = true;
  in.validation_jobs = 0;
  EXPECT_NEAR(EstimateSecondsLeft(in), 21 * 30 / 2.0, 1e-9);
}

TEST(EvolutionEtaTest, ValidateAllCountsTheAlgorithmsStillToBeTrained) {
  EtaInputs in;
  in.offspring = 10;
  in.offspring_batches_left = 2;
  in.validate_all = true;
  in.children = 10;
  in.cache_hits = 5;  // 5 new a generation
  in.train_jobs = 6;
  in.train_job_core_seconds = 1;
  in.cores = 1;
  // 2 batches of 5, then validation of the 6 + 10 trained and the warm start
  EXPECT_NEAR(EstimateSecondsLeft(in), 10 + 17, 1e-9);
}

// Completes every job at once with a synthetic result that says it took 10 core-seconds.
class InstantRunner : public JobRunner {
 public:
  void Drain(ExperimentStore& store, const std::function<void()>& tick) override {
    while (std::optional<Job> job = store.ClaimJob("instant", 60)) {
      EvaluationRecord r;
      r.functional_hash = job->functional_hash;
      r.phase = job->phase;
      // a fitness from the hash, so NSGA-II has something to rank
      r.perf = std::stoul(job->functional_hash.substr(0, 4), nullptr, 16) / 65536.0;
      r.gen = std::stoul(job->functional_hash.substr(4, 4), nullptr, 16) / 65536.0;
      r.result_json = R"({"seeds": [{"train_seconds": 8, "eval_seconds": 2}]})";
      store.CompleteJob(job->id, "instant", r);
      if (tick) tick();
    }
  }
};

TEST(EvolutionEtaTest, ARunWhoseGenerationsDifferInSizeIsEstimatedFromItsJobs) {
  // every job costs 10 core-seconds on 1 core: the true time left at any report is 10 s per
  // job still to come; the generations' new jobs vary with their cache hits and invalid ones
  ExperimentConfig config = ParseExperimentConfig(R"(
[experiment]
env = "pendulum_v1"
preset = "quick"
population = 8
offspring = 8
generations = 5
validation_seeds = [100]
[training]
"seeds" = [0]
[workers]
count = 1
)",
                                                  "eta.toml");
  const auto path = std::filesystem::temp_directory_path() / "metapg_evolution_eta_sizes.db";
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  auto store = ExperimentStore::Open(path.string());
  InstantRunner runner;
  std::vector<std::pair<double, int>> reports;  // (ETA, jobs finished) in generations 1..
  Evolution evolution(config, *store, runner, [&](const EvolutionProgress& p) {
    if (p.stage == "generation" && p.generation >= 1) {
      reports.emplace_back(p.eta_seconds, p.jobs.done + p.jobs.failed);
    }
  });
  evolution.Run();
  const int total = store->CountJobs().done;
  ASSERT_FALSE(reports.empty());
  for (const auto& [eta, finished] : reports) {
    const double actual = 10.0 * (total - finished);
    EXPECT_GT(eta, 0.5 * actual) << finished << " of " << total << " jobs done";
    EXPECT_LT(eta, 2.0 * actual) << finished << " of " << total << " jobs done";
  }
}

}  // namespace
}  // namespace metapg
