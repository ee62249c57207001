#include "metapg/report/algorithm_card.h"

#include <sstream>

#include "metapg/export/pytorch_export.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/graph/dot_printer.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_file.h"
#include "metapg/report/graph_svg.h"
#include "metapg/report/html_text.h"
#include "metapg/report/report_charts.h"
#include "metapg/search/evaluate_job.h"
#include "metapg/search/failed_evaluations.h"

namespace metapg {
namespace {

std::string ShellWord(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789._,=/:-") == std::string::npos) {
    return word;
  }
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string ShortHash(const std::string& hash) { return hash.substr(0, 12); }

std::string GraphFileName(const AlgorithmData& a) {
  return (a.warm_start ? std::string("warm_start") : "algorithm") + "_" + ShortHash(a.hash) +
         ".json";
}

void ScoreRow(std::ostringstream& out, const char* phase,
              const std::optional<EvaluationRecord>& r) {
  out << "<tr><td>" << phase << "</td>";
  if (!r) {
    out << "<td colspan=\"7\">not evaluated</td></tr>\n";
    return;
  }
  if (r->status == EvaluationStatus::kFailed) {  // no score: the stored one only ranks it
    out << "<td colspan=\"5\" class=\"failed\">failed</td><td>" << StatusName(r->status)
        << "</td><td>" << HtmlEscape(r->reason) << "</td></tr>\n";
    return;
  }
  out << "<td>" << Fixed(r->perf) << "</td><td>" << Fixed(r->gen) << "</td><td>"
      << Fixed(r->perf_mean) << " ± " << Fixed(r->perf_std) << "</td><td>" << Fixed(r->gen_mean)
      << " ± " << Fixed(r->gen_std) << "</td><td>" << r->seeds << "</td><td>"
      << StatusName(r->status) << "</td><td>" << HtmlEscape(r->reason) << "</td></tr>\n";
}

void Card(std::ostringstream& out, const ReportData& data, size_t index, const Graph& warm_start) {
  const AlgorithmData& a = data.algorithms[index];
  out << "<article class=\"card\" id=\"card-" << HtmlEscape(a.hash) << "\" data-card=\""
      << HtmlEscape(a.hash) << "\"" << (a.warm_start ? " data-warm-start=\"true\"" : "") << ">\n"
      << "<details open><summary><span class=\"swatch\" style=\"background:"
      << AlgorithmColor(index) << "\"></span><b>" << HtmlEscape(a.label) << "</b> <code>"
      << HtmlEscape(a.hash) << "</code>";
  if (IsFailed(a.validation)) {
    out << " · validation failed";
  } else if (a.validation) {
    out << " · validation f_perf " << Fixed(a.validation->perf) << ", f_gen "
        << Fixed(a.validation->gen);
  } else if (a.train) {
    out << " · training f_perf " << Fixed(a.train->perf) << ", f_gen " << Fixed(a.train->gen);
  }
  out << "</summary>\n<div class=\"card-body\">\n<div class=\"card-graph\">"
      << DrawGraphSvg(a.graph, warm_start) << "</div>\n<div class=\"card-text\">\n";
  if (!a.warm_start)
    out << "<p class=\"legend\"><span class=\"changed\"></span> nodes that compute "
           "something the warm start does not</p>\n";
  out << "<h4>Equations</h4><pre class=\"equations\">" << HtmlEscape(PrintEquations(a.graph))
      << "</pre>\n";
  if (!a.settings.empty()) {  // evolved with the graph: part of the algorithm
    out << "<h4>Training settings</h4><pre class=\"settings\">"
        << HtmlEscape(GenomeSettingsLines(a.settings)) << "</pre>\n";
  }
  out << "<h4>Scores</h4><table><tr><th>phase</th><th>f_perf</th><th>f_gen</th>"
         "<th>perf mean ± std</th><th>gen mean ± std</th><th>seeds</th><th>status</th>"
         "<th>reason</th></tr>\n";
  ScoreRow(out, "meta-validation", a.validation);
  ScoreRow(out, "meta-training", a.train);
  out << "</table>\n";
  if (!a.details.seeds.empty()) {
    out << "<h4>Per seed (" << (a.details_phase == "validate" ? "meta-validation" : "meta-training")
        << ")</h4><table class=\"seeds\"><tr><th>seed</th><th>status</th><th>perf</th>"
           "<th>gen</th><th>reason</th></tr>\n";
    for (const SeedRow& s : a.details.seeds) {
      out << "<tr><td>" << s.seed << "</td><td>" << HtmlEscape(s.status) << "</td><td>"
          << Fixed(s.perf) << "</td><td>" << Fixed(s.gen) << "</td><td>" << HtmlEscape(s.reason)
          << "</td></tr>\n";
    }
    out << "</table>\n";
  }
  if (!a.details.configs.empty()) {
    // one row per swept value: folded, the charts above show them at a glance
    out << "<details class=\"configs\"><summary><b>Mean return per configuration</b> ("
        << a.details.configs.size()
        << " configurations)</summary><table class=\"configs\"><tr><th>sweep</th>"
           "<th>configuration</th><th>mean return</th><th>episodes</th></tr>\n";
    for (const ConfigReturn& c : a.details.configs) {
      out << "<tr" << (c.training ? " class=\"training\"" : "") << "><td>" << HtmlEscape(c.sweep)
          << "</td><td>"
          << (c.param.empty() ? std::string("training")
                              : HtmlEscape(c.param) + " = " + Fixed(c.value, 3))
          << "</td><td>" << Fixed(c.mean_return, 1) << "</td><td>" << c.episodes << "</td></tr>\n";
    }
    out << "</table></details>\n";
  }
  out << "<h4>Retrain it</h4><pre class=\"command\">"
      << HtmlEscape(RetrainCommand(data, GraphFileName(a), a.settings))
      << "</pre>\n<p class=\"note\">The run's training settings on the seeds it trained "
         "(derived from the listed ones and the experiment seed, as in the per-seed table): "
         "it repeats the card's scores.</p>\n<h4>Download</h4><ul "
      << "class=\"downloads\">\n";
  for (const Download& d : CardDownloads(a)) {
    out << "<li><a download=\"" << HtmlEscape(d.file_name) << "\" href=\"data:" << d.mime
        << ";charset=utf-8," << PercentEncode(d.text) << "\">" << HtmlEscape(d.label)
        << "</a> <code>" << HtmlEscape(d.file_name) << "</code></li>\n";
  }
  out << "</ul>\n</div></div></details></article>\n";
}

}  // namespace

std::vector<Download> CardDownloads(const AlgorithmData& a) {
  const std::string stem =
      a.warm_start ? "warm_start_" + ShortHash(a.hash) : "algorithm_" + ShortHash(a.hash);
  std::vector<Download> downloads = {
      {GraphFileName(a), "graph file (JSON)", "application/json", GraphToJson(a.graph)},
      {stem + ".dot", "drawing (Graphviz DOT)", "text/vnd.graphviz", PrintDot(a.graph)},
      {stem + ".txt", "equations", "text/plain", PrintEquations(a.graph)}};
  // both action spaces export; the on-policy trainer's graphs do not (yet)
  if (CanExportPytorch(a.graph)) {
    downloads.push_back({stem + ".py", "PyTorch losses (docs/EXPORT.md)", "text/x-python",
                         ExportPytorch(a.graph, {.source = GraphFileName(a)})});
  }
  return downloads;
}

std::string RetrainCommand(const ReportData& data, const std::string& graph_file,
                           const GenomeValues& settings) {
  const CandidateOptions options = WithGenomeValues(data.config, settings).training;
  const CandidateOptions preset = PresetOptions(data.config.preset, options.train.env);
  std::string out = "metapg train --graph " + ShellWord(graph_file) + " --env " +
                    ShellWord(options.train.env) + " --preset " + ShellWord(data.config.preset);
  // the seeds the evaluation trained, not the listed ones they are derived from
  const CandidateOptions trained =
      PhaseOptions(WithGenomeValues(data.config, settings),
                   data.validated ? EvaluationPhase::kValidate : EvaluationPhase::kTrain);
  out += " --seeds " + GetSetting(trained, "seeds");
  for (const SettingInfo& s : TrainingSettings()) {
    if (s.key == "seeds" || s.key == "threads") continue;
    const std::string value = GetSetting(options, s.key);
    if (value != GetSetting(preset, s.key)) {
      out += " \\\n    --set " + ShellWord(std::string(s.key) + "=" + value);
    }
  }
  return out;
}

std::string RenderAlgorithmCard(const ReportData& data, size_t index, const Graph& warm_start) {
  std::ostringstream out;
  Card(out, data, index, warm_start);
  return out.str();
}

}  // namespace metapg
