// metapg train: train agents with one loss graph on several seeds and score it (Eq. 1-3).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "apps/metapg/commands.h"
#include "metapg/config/warmup_check.h"
#include "metapg/core/error.h"
#include "metapg/fitness/candidate.h"
#include "metapg/fitness/result_json.h"
#include "metapg/fitness/training_eta.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/graph/warm_start.h"
#include "metapg/rl/task_inputs.h"
#include "metapg/search/evolution_eta.h"
#include "metapg/tensor/precision.h"

namespace metapg::cli {
namespace {

struct TrainArgs {
  std::string graph;  // empty: the task's SAC (sac, or sac_discrete on a discrete task)
  std::string env = "pendulum";
  std::string preset = "paper";
  std::string seeds;
  int threads = -1;
  std::vector<std::string> settings;
  std::string json_path;
};

// Live progress from the training threads: one line per finished episode of any seed.
class Progress {
 public:
  Progress(int seeds, int episodes, int threads) : eta_(seeds, episodes, threads) {}

  void Episode(uint64_t seed, const EpisodeRecord& e, int episodes) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double elapsed = Seconds();
    eta_.EpisodeFinished(seed, elapsed, e.env_steps, e.updates);
    const int64_t updates_before = last_updates_[seed];
    last_updates_[seed] = e.updates;
    total_updates_ += e.updates - updates_before;
    // the rate counts from the episode in which learning started, not through the warm-up
    if (learning_since_ < 0 && total_updates_ > 0) learning_since_ = previous_elapsed_;
    previous_elapsed_ = elapsed;
    const double learning_seconds = learning_since_ < 0 ? 0.0 : elapsed - learning_since_;
    const double eta = eta_.SecondsLeft(elapsed);
    const std::string eta_text = FormatEta(eta);  // the status lines' text: "3 h 20 min"
    std::printf(
        "seed %llu  episode %d/%d  steps %lld  return %.1f  L_pi %.3g  L_Q %.3g  "
        "entropy %.2f  updates/s %.0f  elapsed %.0fs  ETA %s\n",
        static_cast<unsigned long long>(seed), e.episode + 1, episodes,
        static_cast<long long>(e.env_steps), e.episode_return, e.policy_loss, e.critic_loss,
        e.policy_entropy, learning_seconds > 0 ? total_updates_ / learning_seconds : 0.0, elapsed,
        eta_text.c_str());
    std::fflush(stdout);
  }

 private:
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  std::mutex mutex_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  TrainingEta eta_;
  int64_t total_updates_ = 0;
  double learning_since_ = -1.0;
  double previous_elapsed_ = 0.0;
  std::map<uint64_t, int64_t> last_updates_;
};

double Mean(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v) {
    if (x == x) {
      s += x;
      ++n;
    }
  }
  return n ? s / n : NAN;
}

void PrintSummary(const CandidateResult& r, const CandidateOptions& o) {
  const PerturbationFamily family = ResolveFamily(o.train);
  std::printf("\nper-seed scores (normalized to [0, 1]):\n");
  for (const SeedOutcome& s : r.seeds) {
    std::printf("  seed %-4llu %-9s perf %.3f  gen %.3f  %lld steps in %.1fs (+%.1fs eval)%s%s\n",
                static_cast<unsigned long long>(s.run.seed), ToString(s.run.status).c_str(),
                s.score.perf, s.score.gen, static_cast<long long>(s.run.env_steps),
                s.run.train_seconds, s.run.eval_seconds, s.run.reason.empty() ? "" : "  ",
                s.run.reason.c_str());
  }
  std::printf("\nmean evaluation return per configuration (over seeds and episodes):\n");
  std::vector<double> train;
  for (const SeedOutcome& s : r.seeds) {
    for (double x : s.run.evaluation.train) train.push_back(x);
  }
  std::printf("  %-12s %-10s %10.1f\n", "train", ParamsToString(family.train).c_str(), Mean(train));
  for (size_t w = 0; w < family.sweeps.size(); ++w) {
    for (size_t c = 0; c < family.sweeps[w].values.size(); ++c) {
      std::vector<double> returns;
      for (const SeedOutcome& s : r.seeds) {
        if (w < s.run.evaluation.sweeps.size()) {
          for (double x : s.run.evaluation.sweeps[w][c]) returns.push_back(x);
        }
      }
      if (returns.empty()) continue;
      std::printf("  %-12s %s=%-8g %10.1f\n", family.sweeps[w].name.c_str(),
                  family.sweeps[w].param.c_str(), family.sweeps[w].values[c], Mean(returns));
    }
  }
  const StabilityAdjusted& f = r.fitness;
  std::printf("\nfitness (mean − κ·std over %d seeds, κ = %g): perf %.4f  gen %.4f\n", f.seeds,
              o.kappa, f.perf, f.gen);
  std::printf("  raw: perf %.4f ± %.4f  gen %.4f ± %.4f  status %s  diverged seeds %d  %.1fs\n",
              f.perf_mean, f.perf_std, f.gen_mean, f.gen_std, ToString(r.status).c_str(),
              r.diverged_seeds, r.seconds);
  // the third objective a run may rank on (experiment.objectives); always measured
  std::printf("  sample efficiency: f_sample %.4f (raw %.4f ± %.4f)\n", f.sample, f.sample_mean,
              f.sample_std);
}

void Run(const TrainArgs& args) {
  CandidateOptions options = PresetOptions(args.preset, args.env);
  ApplySettings(options, args.settings);
  if (!args.seeds.empty()) ApplySetting(options, "seeds", args.seeds);
  if (args.threads >= 0) options.threads = args.threads;
  RequirePrecisionSupported(options.train.learner.precision);  // before any training
  // a diagnostic run may mean it (an untrained policy's scores); evolve and tune refuse it
  if (const std::string reason = NeverLearnsReason(options); !reason.empty()) {
    std::fprintf(stderr, "warning: %s\n", reason.c_str());
  }
  const ActionSpace space = TaskGraphInputs(args.env).action_space;
  const std::string name = args.graph.empty() ? DefaultWarmStart(space, options.train.trainer)
                           : IsWarmStartName(args.graph) ? WarmStartForActions(args.graph, space)
                                                         : args.graph;
  const bool warm_start = IsWarmStartName(name);
  const Graph graph = warm_start ? WarmStart(name) : LoadGraphFile(name);
  Validate(graph);
  CheckInputsOffered(graph, TaskGraphInputs(args.env, options.train.trainer), name, args.env);

  std::printf("training '%s' on %s (%s preset), seeds %s\n", name.c_str(), args.env.c_str(),
              args.preset.c_str(), GetSetting(options, "seeds").c_str());
  for (const SettingInfo& s : TrainingSettings()) {
    std::printf("  %-24s %s\n", std::string(s.key).c_str(), GetSetting(options, s.key).c_str());
  }
  Progress progress(static_cast<int>(options.seeds.size()), RecordsPerSeed(options.train),
                    SeedThreads(options, options.seeds.size()));
  const CandidateResult result = EvaluateCandidate(
      graph, options,
      [&](uint64_t seed, const EpisodeRecord& e, int n) { progress.Episode(seed, e, n); });
  PrintSummary(result, options);
  if (!args.json_path.empty()) {
    std::ofstream out(args.json_path);
    if (!out) throw InputError(args.json_path + ": cannot write the result");
    out << CandidateResultToJson(result, options).dump(1) << "\n";
    std::printf("wrote %s\n", args.json_path.c_str());
  }
}

}  // namespace

void AddTrainCommand(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand("train", "train agents with a loss graph and score it");
  train->add_option("--graph", args->graph,
                    "a graph file or a warm start (default: sac, or sac_discrete on a discrete "
                    "task)");
  train->add_option("--env", args->env, "environment (see `metapg env list`)");
  train->add_option("--preset", args->preset, "paper (Tables 2-3, default) or quick")
      ->check(CLI::IsMember({"paper", "quick"}));
  train->add_option("--seeds", args->seeds, "comma-separated seeds, e.g. 0,1,2");
  train->add_option("--threads", args->threads, "seeds trained side by side (0: one per core)")
      ->check(CLI::NonNegativeNumber);
  train->add_option("--set", args->settings, "KEY=VALUE overrides (see --list-settings)");
  train->add_option("--json", args->json_path, "write the full result as JSON");
  train->add_flag_callback(
      "--list-settings",
      [] {
        for (const SettingInfo& s : TrainingSettings()) {
          std::printf("%-24s %s\n", std::string(s.key).c_str(), std::string(s.description).c_str());
        }
        std::exit(0);
      },
      "list the keys --set accepts");
  train->callback([args] { Run(*args); });
}

}  // namespace metapg::cli
