#include "metapg/report/report_data.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "metapg/env/env_spec.h"
#include "metapg/env/registry.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/moo/hypervolume.h"
#include "metapg/moo/non_dominated_sort.h"
#include "metapg/report/run_environment.h"
#include "metapg/rl/trainer.h"
#include "metapg/search/job_runner.h"
#include "metapg/search/objective_set.h"
#include "metapg/search/stored_data.h"

namespace metapg {
namespace {

using nlohmann::json;

const json& Field(const json& object, const char* key) {
  static const json kNull;
  if (!object.is_object()) return kNull;
  const auto it = object.find(key);
  return it == object.end() ? kNull : *it;
}

double Number(const json& object, const char* key) {
  const json& v = Field(object, key);
  return v.is_number() ? v.get<double>() : 0.0;
}

std::string Text(const json& object, const char* key) {
  const json& v = Field(object, key);
  return v.is_string() ? v.get<std::string>() : "";
}

// Sum and count of the finite returns of a JSON array (null marks a faulted episode).
struct Accumulator {
  double sum = 0;
  int count = 0;
  void Add(const json& returns) {
    if (!returns.is_array()) return;
    for (const json& r : returns) {
      if (r.is_number() && std::isfinite(r.get<double>())) {
        sum += r.get<double>();
        ++count;
      }
    }
  }
};

// The small part of an evaluation the generation view needs (result_json left out: a
// paper-scale store holds thousands).
struct Outcome {
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string reason;
  double perf = 0, gen = 0, seconds = 0;
  Objectives objectives;  // the run's objectives, in its order
};

class OutcomeCache {
 public:
  OutcomeCache(ExperimentStore& store, const ExperimentConfig& config)
      : store_(store), config_(config) {}
  const std::optional<Outcome>& Find(const std::string& hash) {
    auto it = cache_.find(hash);
    if (it != cache_.end()) return it->second;
    std::optional<Outcome> outcome;
    if (!hash.empty()) {
      if (std::optional<EvaluationRecord> r =
              store_.FindEvaluation(hash, EvaluationPhase::kTrain)) {
        outcome =
            Outcome{r->status, r->reason, r->perf, r->gen, r->seconds, ObjectivesOf(*r, config_)};
      }
    }
    return cache_.emplace(hash, std::move(outcome)).first->second;
  }

 private:
  ExperimentStore& store_;
  const ExperimentConfig& config_;
  std::unordered_map<std::string, std::optional<Outcome>> cache_;
};

std::vector<GenerationData> ReadGenerations(ExperimentStore& store, const ExperimentConfig& config,
                                            std::unordered_map<int64_t, std::string>& hashes) {
  OutcomeCache outcomes(store, config);
  std::vector<GenerationData> out;
  std::set<std::string> seen;
  auto hash_of = [&](int64_t id) -> const std::string& {
    auto it = hashes.find(id);
    if (it == hashes.end()) it = hashes.emplace(id, store.GraphHash(id)).first;
    return it->second;
  };
  for (int r = 0; r < config.evolution.repeats; ++r) {
    const std::optional<int> last = store.LastGeneration(r);
    if (!last) break;  // repeats run in order
    for (int g = 0; g <= *last; ++g) {
      const std::optional<ExperimentStore::Generation> saved = store.LoadGeneration(r, g);
      if (!saved) continue;
      const json extra = ParseStoredJson(store, saved->extra_json, "a generation's header");
      const size_t parents = std::min(
          Field(extra, "parents").is_number_unsigned() ? extra["parents"].get<size_t>() : 0,
          saved->population.size());
      GenerationData data;
      data.repeat = r;
      data.generation = g;
      for (size_t i = 0; i < saved->population.size(); ++i) {
        const std::string& hash = hash_of(saved->population[i]);
        const std::optional<Outcome>& outcome = outcomes.Find(hash);
        if (i < parents) {
          data.parents.push_back(outcome ? outcome->objectives : WorstObjectives(config));
        } else {
          ++data.children;
          if (hash.empty()) {
            ++data.invalid;
            continue;
          }
          if (seen.count(hash)) {
            ++data.cache_hits;
            continue;
          }
        }
        if (hash.empty() || !seen.insert(hash).second || !outcome) continue;
        ++data.evaluations;
        data.job_seconds += outcome->seconds;
        if (outcome->status == EvaluationStatus::kDiverged) ++data.diverged;
        if (outcome->status == EvaluationStatus::kEarlyStopped) ++data.early_stopped;
        if (outcome->status == EvaluationStatus::kFailed) {
          ++data.failed;
          data.failures.push_back(hash + ": " + outcome->reason);
        }
      }
      data.on_front.assign(data.parents.size(), false);
      const NonDominatedSorting sorted = NonDominatedSort(data.parents);
      std::set<Objectives> distinct;
      std::vector<Objectives> front;
      if (!sorted.fronts.empty()) {
        for (size_t i : sorted.fronts[0]) {
          data.on_front[i] = true;
          if (distinct.insert(data.parents[i]).second) front.push_back(data.parents[i]);
        }
      }
      data.hypervolume = Hypervolume(front, WorstObjectives(config));
      out.push_back(std::move(data));
    }
  }
  return out;
}

AlgorithmData ReadAlgorithm(ExperimentStore& store, int64_t graph_id, const std::string& hash,
                            const std::map<std::string, double>& training_values) {
  AlgorithmData a;
  a.graph_id = graph_id;
  a.hash = hash;
  a.graph = LoadStoredGraph(store, graph_id);
  a.settings = LoadStoredGenomeValues(store, graph_id);
  a.train = store.FindEvaluation(hash, EvaluationPhase::kTrain);
  a.validation = store.FindEvaluation(hash, EvaluationPhase::kValidate);
  const std::optional<EvaluationRecord>& detailed = a.validation ? a.validation : a.train;
  if (detailed) {
    a.details_phase = std::string(PhaseName(detailed->phase));
    a.details = ReadResultDetails(
        ParseStoredJson(store, detailed->result_json, "an evaluation's result"), training_values);
  }
  return a;
}

}  // namespace

ResultDetails ReadResultDetails(const json& result,
                                const std::map<std::string, double>& training_values) {
  ResultDetails out;
  const json& seeds = Field(result, "seeds");
  if (!seeds.is_array()) return out;
  Accumulator train;
  // per sweep index: name, param and, per config index, value and returns
  struct Sweep {
    std::string name, param;
    std::vector<std::pair<double, Accumulator>> configs;
  };
  std::vector<Sweep> sweeps;
  for (const json& seed : seeds) {
    SeedRow row;
    row.seed = Field(seed, "seed").is_number_unsigned() ? seed["seed"].get<uint64_t>() : 0;
    row.status = Text(seed, "status");
    row.reason = Text(seed, "reason");
    row.perf = Number(seed, "perf");
    row.gen = Number(seed, "gen");
    out.seeds.push_back(row);
    train.Add(Field(seed, "train_returns"));
    const json& seed_sweeps = Field(seed, "sweeps");
    for (size_t s = 0; seed_sweeps.is_array() && s < seed_sweeps.size(); ++s) {
      if (sweeps.size() <= s) {
        sweeps.push_back({Text(seed_sweeps[s], "name"), Text(seed_sweeps[s], "param"), {}});
      }
      const json& configs = Field(seed_sweeps[s], "configs");
      for (size_t c = 0; configs.is_array() && c < configs.size(); ++c) {
        if (sweeps[s].configs.size() <= c) {
          sweeps[s].configs.push_back({Number(configs[c], "value"), {}});
        }
        sweeps[s].configs[c].second.Add(Field(configs[c], "returns"));
      }
    }
    SeedSeries series;
    series.seed = row.seed;
    const json& episodes = Field(seed, "episodes");
    for (size_t e = 0; episodes.is_array() && e < episodes.size(); ++e) {
      const json& ep = episodes[e];
      series.episodes.push_back({static_cast<int64_t>(Number(ep, "env_steps")),
                                 Number(ep, "return"), Number(ep, "policy_entropy"),
                                 Number(ep, "policy_grad_norm")});
    }
    if (!series.episodes.empty()) out.series.push_back(std::move(series));
  }
  if (train.count > 0) {
    out.configs.push_back({"train", "", 0.0, train.sum / train.count, train.count, true});
  }
  for (const Sweep& sweep : sweeps) {
    const auto nominal = training_values.find(sweep.param);
    for (const auto& [value, returns] : sweep.configs) {
      if (returns.count == 0) continue;
      const bool training =
          nominal != training_values.end() && std::abs(value - nominal->second) < 1e-9;
      out.configs.push_back(
          {sweep.name, sweep.param, value, returns.sum / returns.count, returns.count, training});
    }
  }
  return out;
}

ReportData ReadReportData(ExperimentStore& store) {
  ReportData data;
  data.store_path = store.path();
  data.config = LoadStoredConfig(store);
  data.config_toml = store.GetMeta("config").value_or("");
  data.config_hash = store.GetMeta("config_hash").value_or("");
  data.run_version = store.GetMeta("metapg_version").value_or("");
  data.machines = RecordedMachines(store);
  data.jobs = store.CountJobs();
  InProcessRunner unused(data.config);
  Evolution evolution(data.config, store, unused);
  data.summary = evolution.Summarize();
  data.pareto = evolution.Results();
  data.validated = !data.pareto.empty();
  for (const ParetoEntry& e : data.pareto) {
    data.pareto_equations.push_back(PrintEquations(LoadStoredGraph(store, e.graph_id)));
  }
  std::unordered_map<int64_t, std::string> hashes;
  data.generations = ReadGenerations(store, data.config, hashes);

  const PerturbationFamily family = ResolveFamily(data.config.training.train);
  const EnvParams training_params =
      ResolveParams(FindEnv(data.config.training.train.env).spec, family.train);
  std::map<std::string, double> training_values(training_params.begin(), training_params.end());
  for (const ParamSweep& sweep : family.sweeps) {
    data.sweeps.push_back({sweep.name, sweep.param, training_values[sweep.param]});
  }

  // the warm start, then the front: validated, or the latest training front while running
  std::vector<std::pair<int64_t, std::string>> members;  // graph id, hash
  std::string warm_hash;
  int64_t warm_id = 0;
  if (data.validated) {
    for (const ParetoEntry& e : data.pareto) {
      if (e.warm_start) {
        warm_id = e.graph_id;
        warm_hash = e.functional_hash;
      } else if (e.on_front) {
        members.emplace_back(e.graph_id, e.functional_hash);
      }
    }
  } else if (!data.generations.empty()) {
    const GenerationData& latest = data.generations.back();
    const ExperimentStore::Generation saved =
        *store.LoadGeneration(latest.repeat, latest.generation);
    const std::optional<ExperimentStore::Generation> first = store.LoadGeneration(0, 0);
    if (first && !first->population.empty()) {
      warm_id = first->population[0];
      warm_hash = hashes[warm_id];
    }
    std::set<std::string> listed = {warm_hash};
    for (size_t i = 0; i < latest.parents.size(); ++i) {
      const std::string& hash = hashes[saved.population[i]];
      if (latest.on_front[i] && !hash.empty() && listed.insert(hash).second) {
        members.emplace_back(saved.population[i], hash);
      }
    }
  }
  if (warm_id != 0) {
    AlgorithmData warm = ReadAlgorithm(store, warm_id, warm_hash, training_values);
    warm.warm_start = true;
    warm.label = "warm start (" + data.config.evolution.warm_start + ")";
    data.algorithms.push_back(std::move(warm));
  }
  for (size_t k = 0; k < members.size(); ++k) {
    AlgorithmData a = ReadAlgorithm(store, members[k].first, members[k].second, training_values);
    a.label = (data.validated ? "front " : "training front ") + std::to_string(k + 1);
    data.algorithms.push_back(std::move(a));
  }
  return data;
}

}  // namespace metapg
