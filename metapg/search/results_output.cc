#include "metapg/search/results_output.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "metapg/core/error.h"
#include "metapg/graph/dot_printer.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_file.h"
#include "metapg/moo/non_dominated_sort.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/search/objective_set.h"
#include "metapg/search/stored_data.h"

namespace metapg {
namespace {

using nlohmann::json;

bool Failed(const EvaluationRecord& r) { return r.status == EvaluationStatus::kFailed; }

json Scores(const EvaluationRecord& r) {
  if (Failed(r)) {  // no scores: the stored ones are placeholders the search ranks last
    return {{"perf", nullptr},     {"gen", nullptr},      {"perf_mean", nullptr},
            {"perf_std", nullptr}, {"gen_mean", nullptr}, {"gen_std", nullptr},
            {"seeds", r.seeds},    {"status", "failed"},  {"reason", r.reason},
            {"seconds", r.seconds}};
  }
  return {{"perf", r.perf},           {"gen", r.gen},
          {"perf_mean", r.perf_mean}, {"perf_std", r.perf_std},
          {"gen_mean", r.gen_mean},   {"gen_std", r.gen_std},
          {"seeds", r.seeds},         {"status", std::string(StatusName(r.status))},
          {"reason", r.reason},       {"seconds", r.seconds}};
}

// Scores with f_sample's, for a three-objective run.
json ScoresWithSample(const EvaluationRecord& r) {
  json scores = Scores(r);
  const bool failed = Failed(r);
  scores["sample"] = failed ? json(nullptr) : json(SampleOf(r));
  scores["sample_mean"] = failed ? json(nullptr) : json(SampleMeanOf(r));
  scores["sample_std"] = failed ? json(nullptr) : json(SampleStdOf(r));
  return scores;
}

// sample,sample_mean,sample_std; empty fields when the evaluation failed.
std::string CsvSample(const EvaluationRecord& r) {
  if (Failed(r)) return ",,";
  char cells[128];
  std::snprintf(cells, sizeof cells, "%.6f,%.6f,%.6f", SampleOf(r), SampleMeanOf(r),
                SampleStdOf(r));
  return cells;
}

std::string SampleCell(const EvaluationRecord& r) {
  if (Failed(r)) return "failed";
  char c[64];
  std::snprintf(c, sizeof c, "%.3f (%.3f±%.3f)", SampleOf(r), SampleMeanOf(r), SampleStdOf(r));
  return c;
}

void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw InputError(path.string() + ": cannot write");
  out << text;
}

// perf,gen,perf_mean,perf_std,gen_mean,gen_std; empty fields when the evaluation failed.
std::string CsvScores(const EvaluationRecord& r) {
  if (Failed(r)) return ",,,,,";
  char cells[256];
  std::snprintf(cells, sizeof cells, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", r.perf, r.gen, r.perf_mean,
                r.perf_std, r.gen_mean, r.gen_std);
  return cells;
}

// A table cell: "adjusted (mean±std)", or "failed" (no score).
std::string Cell(const EvaluationRecord& r, bool gen) {
  if (Failed(r)) return "failed";
  char c[64];
  std::snprintf(c, sizeof c, "%.3f (%.3f±%.3f)", gen ? r.gen : r.perf,
                gen ? r.gen_mean : r.perf_mean, gen ? r.gen_std : r.perf_std);
  return c;
}

// The equations, then the [genome] settings the algorithm trains with, if any.
std::string EquationsWithSettings(const Graph& graph, const GenomeValues& settings) {
  std::string out = PrintEquations(graph);
  if (!settings.empty())
    out += "\ntraining settings (evolved with the graph):\n" + GenomeSettingsLines(settings);
  return out;
}

std::string RowLabel(const ParetoEntry& e, int rank) {
  return "rank " + std::to_string(rank) + " (" + e.functional_hash + ")";
}

std::string Name(const ParetoEntry& e, int rank) {
  return (e.warm_start ? std::string("warm_start") : "pareto_" + std::to_string(rank)) + "_" +
         e.functional_hash;
}

}  // namespace

void WriteResults(const std::string& dir, const std::vector<ParetoEntry>& entries,
                  ExperimentStore& store, bool sample) {
  namespace fs = std::filesystem;
  const fs::path root(dir);
  fs::create_directories(root / "graphs");
  json list = json::array();
  std::ostringstream csv;
  csv << "rank,functional_hash,warm_start,pareto,valid_perf,valid_gen,valid_perf_mean,"
         "valid_perf_std,valid_gen_mean,valid_gen_std,train_perf,train_gen,train_perf_mean,"
         "train_perf_std,train_gen_mean,train_gen_std,train_status,graph_file,valid_status"
      << (sample ? ",valid_sample,valid_sample_mean,valid_sample_std,train_sample,"
                   "train_sample_mean,train_sample_std"
                 : "")
      << "\n";
  int rank = 0;
  for (const ParetoEntry& e : entries) {
    ++rank;
    std::string file;
    const Graph graph = LoadStoredGraph(store, e.graph_id);
    if (e.on_front || e.warm_start) {
      const std::string name = Name(e, rank);
      WriteFile(root / "graphs" / (name + ".json"), GraphToJson(graph));
      WriteFile(root / "graphs" / (name + ".txt"), EquationsWithSettings(graph, e.settings));
      WriteFile(root / "graphs" / (name + ".dot"), PrintDot(graph));
      file = "graphs/" + name + ".json";
    }
    list.push_back({{"rank", rank},
                    {"functional_hash", e.functional_hash},
                    {"warm_start", e.warm_start},
                    {"pareto", e.on_front},
                    {"graph_file", file},
                    {"equations", PrintEquations(graph)},
                    {"validation", sample ? ScoresWithSample(e.validation) : Scores(e.validation)},
                    {"training", sample ? ScoresWithSample(e.train) : Scores(e.train)}});
    if (!e.settings.empty()) {  // [genome]: the training settings are part of the algorithm
      json settings = json::object();
      for (const auto& [key, value] : e.settings) settings[key] = value;
      list.back()["settings"] = settings;
    }
    // valid_status last: the columns before it are where earlier readers expect them
    csv << rank << "," << e.functional_hash << "," << e.warm_start << "," << e.on_front << ","
        << CsvScores(e.validation) << "," << CsvScores(e.train) << "," << StatusName(e.train.status)
        << "," << file << "," << StatusName(e.validation.status);
    if (sample) csv << "," << CsvSample(e.validation) << "," << CsvSample(e.train);
    csv << "\n";
  }
  WriteFile(root / "pareto.json", list.dump(1) + "\n");
  WriteFile(root / "pareto.csv", csv.str());
}

std::string FormatParetoTable(const std::vector<ParetoEntry>& entries,
                              const ParetoTableOptions& options) {
  std::ostringstream out;
  char line[256];
  // a [genome] run's keys are longer than a functional hash (HASH-XXXXXXXX)
  int hash_width = 16;
  for (const ParetoEntry& e : entries) {
    hash_width = std::max(hash_width, static_cast<int>(e.functional_hash.size()));
  }
  std::snprintf(line, sizeof line, "%-4s %-6s %-*s %-22s %-22s %-22s %-22s", "rank", "front",
                hash_width, "hash", "valid perf (mean±std)", "valid gen (mean±std)", "train perf",
                "train gen");
  out << line;
  if (options.sample) {
    std::snprintf(line, sizeof line, " %-22s %-22s", "valid sample (mean±std)", "train sample");
    out << line;
  }
  out << "\n";
  int rank = 0, next = 0, hidden = 0;
  for (const ParetoEntry& e : entries) {
    ++rank;
    if (!options.all && !e.on_front && !e.warm_start && next++ >= options.next_rows) {
      ++hidden;
      continue;
    }
    std::snprintf(line, sizeof line, "%-4d %-6s %-*s %-22s %-22s %-22s %-22s", rank,
                  e.on_front ? "*" : "", hash_width, e.functional_hash.c_str(),
                  Cell(e.validation, false).c_str(), Cell(e.validation, true).c_str(),
                  Cell(e.train, false).c_str(), Cell(e.train, true).c_str());
    out << line;
    if (options.sample) {
      std::snprintf(line, sizeof line, " %-22s %-22s", SampleCell(e.validation).c_str(),
                    SampleCell(e.train).c_str());
      out << line;
    }
    out << (e.warm_start ? "  <- warm start" : "") << "\n";
    if (!e.settings.empty()) out << "     settings: " << GenomeValuesText(e.settings) << "\n";
  }
  if (hidden > 0) {
    const std::string dir = options.dir.empty() ? "DIR" : options.dir;
    out << "... and " << hidden << " more of the " << entries.size()
        << " meta-validated algorithms: `metapg show " << dir << " --all` lists every one, as does "
        << dir << "/pareto.csv\n";
  }
  out << ParetoTableFailures(entries).Note();
  FailureTally training;  // said, not counted: the search ranked these last, as low scores
  rank = 0;
  for (const ParetoEntry& e : entries) training.Add(RowLabel(e, ++rank), e.train);
  if (training.failed() > 0) out << "Meta-training: " << training.Summary() << ".\n";
  return out.str();
}

FailureTally ParetoTableFailures(const std::vector<ParetoEntry>& entries) {
  FailureTally tally;
  int rank = 0;
  for (const ParetoEntry& e : entries) tally.Add(RowLabel(e, ++rank), e.validation);
  return tally;
}

std::string FormatRunSummary(const RunSummary& s) {
  char line[512];
  std::snprintf(line, sizeof line,
                "summary: %d generation(s) saved; children %d (cache hits %d, invalid %d); "
                "meta-trained %d (diverged %d, early-stopped %d, failed %d); meta-validated %d\n",
                s.generations, s.children, s.cache_hits, s.invalid, s.trained.total(),
                s.trained.diverged, s.trained.early_stopped, s.trained.failed, s.validated);
  return line;
}

std::string FormatTrainingFront(ExperimentStore& store, bool sample) {
  const std::vector<EvaluationRecord> all = store.AllEvaluations(EvaluationPhase::kTrain);
  std::vector<Objectives> points;
  for (const EvaluationRecord& e : all) {
    points.push_back(sample ? Objectives{e.perf, e.gen, SampleOf(e)} : Objectives{e.perf, e.gen});
  }
  std::ostringstream out;
  out << all.size() << " algorithms meta-trained so far; first front on training fitness:\n";
  if (points.empty()) return out.str();
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %-22s %-22s %s", "hash", "train perf", "train gen",
                sample ? "train sample           status\n" : "status\n");
  out << line;
  // a named result: ranging over fronts[0] of a temporary would dangle
  const NonDominatedSorting sorted = NonDominatedSort(points);
  for (size_t i : sorted.fronts[0]) {
    const EvaluationRecord& e = all[i];
    std::snprintf(line, sizeof line, "%-16s %s   %s   %s%s\n", e.functional_hash.c_str(),
                  Cell(e, false).c_str(), Cell(e, true).c_str(),
                  sample ? (SampleCell(e) + "   ").c_str() : "",
                  std::string(StatusName(e.status)).c_str());
    out << line;
  }
  return out.str();
}

}  // namespace metapg
