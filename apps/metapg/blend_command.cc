// metapg blend: losses between two algorithms (paper §4.4), w·L_A + (1 − w)·L_B for each
// weight, each trained and scored on the validation seeds; the curve of (f_perf, f_gen) along
// w, and where a run is named, each point against the run's validated Pareto front.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/fitness/candidate.h"
#include "metapg/fitness/result_json.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/graph/blend.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/loss/functional_hash.h"
#include "metapg/report/blend_curve.h"
#include "metapg/rl/task_inputs.h"
#include "metapg/search/algorithm_source.h"
#include "metapg/search/evaluate_job.h"
#include "metapg/store/experiment_store.h"
#include "metapg/tensor/precision.h"

namespace metapg::cli {
namespace {

namespace fs = std::filesystem;

struct BlendArgs {
  std::string a, b;
  std::string weights = "0,0.25,0.5,0.75,1";
  std::string out;
  std::string env = "pendulum";
  std::string preset = "quick";
  std::string seeds;  // default: the run's validation seeds (as meta-validation derives them)
  int threads = -1;
  std::vector<std::string> settings;
};

// The run a name like RUN_DIR@perf points into, or "".
std::string RunOf(const std::string& name) {
  const size_t at = name.rfind('@');
  return at == std::string::npos ? "" : name.substr(0, at);
}

struct Point {
  BlendWeight weight;
  std::string hash;
  CandidateResult result;
};

void Run(const BlendArgs& args) {
  if (args.out.empty()) throw InputError("blend: give --out DIR");
  std::vector<BlendWeight> weights;
  {
    std::stringstream list(args.weights);
    std::string item;
    while (std::getline(list, item, ',')) weights.push_back(ParseBlendWeight(item));
    if (weights.empty()) throw InputError("blend --weights: give at least one weight");
  }
  const Algorithm a = ResolveAlgorithm(args.a), b = ResolveAlgorithm(args.b);
  const Graph graph_a = GraphFromJson(a.graph_json, args.a);
  const Graph graph_b = GraphFromJson(b.graph_json, args.b);

  // the training settings and seeds of the run either names (meta-validation's), else the
  // preset's with the default validation seeds
  std::string run = RunOf(args.a);
  if (run.empty()) run = RunOf(args.b);
  CandidateOptions options;
  std::string env = args.env;
  std::vector<ParetoEntry> front;
  std::string config_hash;
  if (!run.empty()) {
    const RunResults results = ReadRunResults(run);
    // the hash the run recorded (its config as given, --set overrides included), which the
    // report compares with
    config_hash = ExperimentStore::Open((fs::path(run) / "experiment.db").string())
                      ->GetMeta("config_hash")
                      .value_or("");
    // exactly meta-validation's: its seeds derived from the experiment's, its settings
    options = PhaseOptions(results.config, EvaluationPhase::kValidate);
    options.threads = 0;
    env = results.config.env;
    for (const ParetoEntry& e : results.entries) {
      if (e.on_front) front.push_back(e);
    }
  } else {
    options = PresetOptions(args.preset, args.env);
    options.seeds = EvolutionSettings{}.validation_seeds;
  }
  ApplySettings(options, args.settings);
  if (!args.seeds.empty()) ApplySetting(options, "seeds", args.seeds);
  if (args.threads >= 0) options.threads = args.threads;
  RequirePrecisionSupported(options.train.learner.precision);

  fs::create_directories(args.out);
  std::printf("blending %s (A, %s) and %s (B, %s) on %s, %zu validation seeds\n", args.a.c_str(),
              a.graph_hash.c_str(), args.b.c_str(), b.graph_hash.c_str(), env.c_str(),
              options.seeds.size());
  std::vector<Point> points;
  for (const BlendWeight& w : weights) {
    const Graph blend = BlendGraphs(graph_a, graph_b, w);
    const std::string name = "blend-" + ToString(w);
    CheckInputsOffered(blend, TaskGraphInputs(env, options.train.trainer), name, env);
    const FunctionalHash hash = ComputeFunctionalHash(blend);
    SaveGraphFile(blend, (fs::path(args.out) / (name + ".json")).string());
    std::printf("w = %-7s %s ...\n", ToString(w).c_str(), hash.hex().c_str());
    std::fflush(stdout);
    Point p{w, hash.hex(), EvaluateCandidate(blend, options)};
    std::ofstream json(fs::path(args.out) / (name + ".result.json"));
    json << CandidateResultToJson(p.result, options).dump(1) << "\n";
    points.push_back(std::move(p));
  }

  const fs::path csv_path = fs::path(args.out) / "curve.csv";
  std::ofstream csv(csv_path);
  if (!csv) throw InputError(csv_path.string() + ": cannot write");
  csv.precision(17);  // every digit: the report places the points against the stored front
  csv << kBlendCurveHeader << "\n";
  std::printf("\n%-8s %-17s %8s %8s %16s %16s %s\n", "w (A)", "hash", "f_perf", "f_gen",
              "perf mean±std", "gen mean±std", front.empty() ? "" : "vs the front");
  for (const Point& p : points) {
    const StabilityAdjusted& f = p.result.fitness;
    const std::string place = front.empty() ? "" : PlaceAgainstFront(f.perf, f.gen, front);
    std::printf("%-8s %-17s %8.4f %8.4f %8.4f±%-7.4f %8.4f±%-7.4f %s\n", ToString(p.weight).c_str(),
                p.hash.c_str(), f.perf, f.gen, f.perf_mean, f.perf_std, f.gen_mean, f.gen_std,
                place.c_str());
    csv << ToString(p.weight) << "," << p.hash << "," << f.perf << "," << f.gen << ","
        << f.perf_mean << "," << f.perf_std << "," << f.gen_mean << "," << f.gen_std << ","
        << f.seeds << "," << place << "\n";
  }
  // what the report needs to say what was blended and how it was scored
  nlohmann::json overrides = args.settings;
  if (!args.seeds.empty()) overrides.push_back("seeds=" + args.seeds);
  const nlohmann::json about = {{"a", args.a},
                                {"b", args.b},
                                {"a_hash", a.graph_hash},
                                {"b_hash", b.graph_hash},
                                {"run", run},
                                {"config_hash", config_hash},
                                {"env", env},
                                {"overrides", overrides}};
  std::ofstream(fs::path(args.out) / "blend.json") << about.dump(1) << "\n";
  if (!front.empty()) {
    std::printf("\nthe run's validated front (stability-adjusted f_perf, f_gen):\n");
    for (const ParetoEntry& e : front) {
      std::printf("  %s  %.4f %.4f%s\n", e.functional_hash.c_str(), e.validation.perf,
                  e.validation.gen, e.warm_start ? "  (warm start)" : "");
    }
  }
  std::printf("wrote %s and the blends' graph and result files\n", csv_path.string().c_str());
  if (!run.empty()) {
    std::printf("draw it in the run's report: metapg report %s --blend %s\n", run.c_str(),
                args.out.c_str());
  }
}

}  // namespace

void AddBlendCommand(CLI::App& app) {
  auto args = std::make_shared<BlendArgs>();
  CLI::App* blend = app.add_subcommand(
      "blend", "train w·L_A + (1 − w)·L_B for each weight on the validation seeds");
  blend->add_option("A", args->a, "sac, a graph file, or RUN_DIR@perf / @gen / @HASH")->required();
  blend->add_option("B", args->b, "the same kinds as A")->required();
  blend->add_option("--weights", args->weights,
                    "weights of A, multiples of 1/16 in [0, 1] (default 0,0.25,0.5,0.75,1)");
  blend->add_option("--out", args->out, "directory for the blends and curve.csv")->required();
  blend->add_option("--env", args->env, "environment when neither names a run (default pendulum)");
  blend->add_option("--preset", args->preset, "preset when neither names a run (default quick)")
      ->check(CLI::IsMember({"paper", "quick"}));
  blend->add_option("--seeds", args->seeds, "seeds instead of the validation seeds");
  blend->add_option("--threads", args->threads, "seeds trained side by side (0: one per core)")
      ->check(CLI::NonNegativeNumber);
  blend->add_option("--set", args->settings, "KEY=VALUE training overrides, as train's");
  blend->callback([args] { Run(*args); });
}

}  // namespace metapg::cli
