#include "metapg/report/html_report.h"

#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/graph/dot_printer.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"
#include "metapg/report/blend_charts.h"
#include "metapg/report/html_text.h"
#include "metapg/report/run_environment.h"
#include "metapg/search/comparison_table.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/search/objective_set.h"
#include "metapg/search/run_tables.h"

#ifndef METAPG_REPORT_WEB_DIR_DEFAULT
#define METAPG_REPORT_WEB_DIR_DEFAULT "metapg/report/web"
#endif

namespace metapg {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A script's text: only "</script" could end the element early (the bundles hold it only in
// strings, where "<\/" means the same).
std::string ScriptSafe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 7 < text.size() && text[i + 1] == '/' &&
        (text.substr(i + 2, 6) == "script" || text.substr(i + 2, 6) == "SCRIPT")) {
      out += "<\\/";
      ++i;
    } else {
      out += text[i];
    }
  }
  return out;
}

// JSON inside <script type="application/json">: '<' only occurs in strings, where \u003c is
// the same character, so nothing in it can end the element.
std::string JsonScriptSafe(const nlohmann::json& value) {
  const std::string text = value.dump();
  std::string out;
  out.reserve(text.size());
  for (char c : text) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

std::string ReadFile(const fs::path& path, const std::string& remedy) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": missing; " + remedy);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A score cell: empty when not evaluated, "failed" when the evaluation failed (no score).
std::string ScoreText(const std::optional<EvaluationRecord>& r, double EvaluationRecord::*score) {
  if (IsFailed(r)) return "failed";
  return r ? Fixed((*r).*score) : "";
}

// The front and the warm start in a table beside the Pareto chart, each linked to its card.
std::string FrontTable(const ReportData& d) {
  std::ostringstream out;
  const bool sample = HasSampleObjective(d.config);
  out << "<figure class=\"front-table\"><table><tr><th>colour</th><th>algorithm</th><th>f_perf</th>"
         "<th>f_gen</th>"
      << (sample ? "<th>f_sample</th>" : "") << "<th>hash</th></tr>\n";
  for (size_t i = 0; i < d.algorithms.size(); ++i) {
    const AlgorithmData& a = d.algorithms[i];
    const std::optional<EvaluationRecord>& r = d.validated ? a.validation : a.train;
    out << "<tr><td><span class=\"swatch\" style=\"background:" << AlgorithmColor(i)
        << "\"></span></td><td><a href=\"#card-" << HtmlEscape(a.hash) << "\">"
        << HtmlEscape(a.label) << "</a></td><td>" << ScoreText(r, &EvaluationRecord::perf)
        << "</td><td>" << ScoreText(r, &EvaluationRecord::gen) << "</td>";
    if (sample) {
      out << "<td>"
          << (IsFailed(r) ? std::string("failed")
              : r         ? Fixed(SampleOf(*r))
                          : "")
          << "</td>";
    }
    out << "<td><code>" << HtmlEscape(a.hash) << "</code></td></tr>\n";
  }
  out << "</table><figcaption>"
      << (d.validated ? "The validated front and the warm start (meta-validation scores)."
                      : "The latest generation's training front and the warm start "
                        "(meta-training scores).")
      << " Each links to its card below.</figcaption></figure>\n";
  return out.str();
}

// The paper's Table 1/4-6 for this run (metapg/search/run_tables.h): the Pareto-optimal
// algorithms, the warm start and, with a tune of SAC, its two configurations; mean ± s.e.m.
// over the validation seeds.
std::string ComparisonTable(const ReportData& d) {
  std::ostringstream out;
  const bool sample = HasSampleObjective(d.config);  // a three-objective run: its column too
  out << "<h3 id=\"comparison\">The paper's comparison (Table 1 layout)</h3>\n<table "
         "class=\"comparison\"><tr><th>algorithm</th><th>f_perf</th><th>f_gen</th>"
      << (sample ? "<th>f_sample</th>" : "") << "</tr>\n";
  const std::vector<ScoreRow> rows =
      RunComparisonRows(d.pareto, d.tuned_sac, d.config.evolution.warm_start);
  for (const ScoreRow& row : rows) {
    out << "<tr><td>" << HtmlEscape(row.label) << "</td>";
    if (IsFailed(row.validation)) {  // no score, whatever the store keeps for ranking
      out << "<td class=\"failed\">failed</td><td class=\"failed\">failed</td>";
      if (sample) out << "<td class=\"failed\">failed</td>";
    } else if (row.validation) {
      out << "<td>" << HtmlEscape(FormatMeanSem(PerfMeanSem(*row.validation))) << "</td><td>"
          << HtmlEscape(FormatMeanSem(GenMeanSem(*row.validation))) << "</td>";
      if (sample)
        out << "<td>" << HtmlEscape(FormatMeanSem(SampleMeanSem(*row.validation))) << "</td>";
    } else {
      out << "<td>not run</td><td>not run</td>";
      if (sample) out << "<td>not run</td>";
    }
    out << "</tr>\n";
  }
  out << "</table>\n";
  if (const FailureTally failures = ScoreTableFailures(rows); failures.failed() > 0) {
    out << "<p class=\"note failed\"><b>Failed:</b> " << HtmlEscape(failures.Summary())
        << ". A failed cell has no score (every attempt of its evaluation failed).</p>\n";
  }
  out << "<p class=\"note\">f_perf and f_gen as the mean ± standard error of the mean "
         "over the validation seeds (Eq. 1 and 2, not stability-adjusted), as the paper's tables "
         "give them. ";
  if (sample) {
    out << "f_sample likewise: the normalized area under the training return curve "
           "(docs/CONFIG.md). ";
  }
  if (d.tuned_sac) {
    out << "Tuned SAC: <code>" << HtmlEscape(d.tuned_sac_dir) << "</code> ("
        << HtmlEscape(d.tuned_sac->config.env)
        << (d.tuned_sac->result.complete ? "" : "; the tune has not finished") << ").";
  } else {
    out << "No tune of SAC given: <code>metapg tune</code>, then <code>metapg report DIR --tune "
           "SAC_TUNE_DIR</code> adds its rows (docs/TUNING.md).";
  }
  out << "</p>\n";
  return out.str();
}

std::string StatusText(const ReportData& d) {
  std::ostringstream out;
  if (d.validated) {
    out << "finished: " << d.summary.generations << " generations saved, " << d.summary.validated
        << " algorithms meta-validated";
  } else {
    out << "running (or interrupted): " << d.summary.generations << " of "
        << d.config.evolution.repeats * (d.config.evolution.generations + 1)
        << " generations saved; jobs done " << d.jobs.done << ", running " << d.jobs.running
        << ", queued " << d.jobs.queued << ", failed " << d.jobs.failed;
  }
  return out.str();
}

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &utc);
  return text;
}

void Charts(std::ostringstream& out, const std::vector<ChartSpec>& charts,
            const std::string& section, const std::string& beside = "") {
  out << "<div class=\"charts\">\n";
  for (const ChartSpec& c : charts) {
    if (c.section != section) continue;
    out << "<figure class=\"chart\"><div class=\"vega\" id=\"chart-" << c.id << "\" data-chart=\""
        << c.id << "\"></div><figcaption>" << HtmlEscape(c.caption)
        << " <a class=\"spec-link\" data-spec=\"" << c.id << "\" href=\"#\">Vega-Lite spec</a>"
        << "</figcaption></figure>\n";
  }
  out << beside << "</div>\n";
}

// Blend curves given with --blend; without, how to make one.
std::string BlendPart(const ReportData& d, const std::vector<ChartSpec>& charts) {
  std::ostringstream out;
  out << "<h3 id=\"blends\">Blended losses (§4.4)</h3>\n";
  if (d.blends.empty()) {
    out << "<p class=\"note\">No blend given: <code>metapg blend DIR@perf DIR@gen --out "
           "BLEND_DIR</code>, then <code>metapg report DIR --blend BLEND_DIR</code> draws its "
           "curve here, over this Pareto set.</p>\n";
    return out.str();
  }
  Charts(out, charts, "blends");
  out << BlendTables(d);
  return out.str();
}

}  // namespace

std::string WebDir() {
  if (const char* dir = std::getenv("METAPG_REPORT_WEB_DIR"); dir != nullptr && *dir != '\0') {
    return dir;
  }
  return METAPG_REPORT_WEB_DIR_DEFAULT;
}

WebAssets LoadWebAssets(const std::string& dir) {
  const fs::path root(dir);
  const std::string npm =
      "the report inlines Vega-Lite from there: run scripts/install-deps "
      "(it runs `npm ci` in " +
      dir +
      "), or point METAPG_REPORT_WEB_DIR at "
      "a folder holding it";
  WebAssets assets;
  assets.vega = ReadFile(root / "node_modules/vega/build/vega.min.js", npm);
  assets.vega_lite = ReadFile(root / "node_modules/vega-lite/build/vega-lite.min.js", npm);
  assets.vega_embed = ReadFile(root / "node_modules/vega-embed/build/vega-embed.min.js", npm);
  const std::string source = "it is part of metapg's source tree (metapg/report/web)";
  assets.script = ReadFile(root / "report.js", source);
  assets.style = ReadFile(root / "report.css", source);
  return assets;
}

std::string RenderHtmlReport(const ReportData& d, const std::vector<ChartSpec>& charts,
                             const WebAssets& assets) {
  std::ostringstream out;
  const std::string title = "metapg report: " + d.config.source;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
      << HtmlEscape(title) << "</title>\n<meta name=\"viewport\" content=\"width=device-width\">\n"
      << "<style>\n"
      << assets.style << "\n</style>\n</head><body>\n<header><h1>metapg report</h1>"
      << "<p class=\"subtitle\"><code>" << HtmlEscape(d.store_path) << "</code> · "
      << HtmlEscape(d.config.env) << " · " << HtmlEscape(StatusText(d)) << " · written " << NowUtc()
      << "</p>\n<nav><a href=\"#pareto\">Pareto set</a><a href=\"#search\">Search</a>"
      << "<a href=\"#generalization\">Generalization</a><a href=\"#training\">Training</a>"
      << "<a href=\"#algorithms\">Algorithms</a><a href=\"#run\">Run</a></nav></header>\n<main>\n";

  out << "<section id=\"pareto\"><h2>Validated Pareto set</h2>\n";
  if (!d.validated) {
    out << "<p class=\"note\">Meta-validation has not run yet; the cards below show the latest "
           "generation's training front.</p>\n";
  }
  Charts(out, charts, "pareto", FrontTable(d));
  if (d.validated) out << ComparisonTable(d) << BlendPart(d, charts);
  out << "</section>\n<section id=\"search\"><h2>The search over generations</h2>\n";
  if (d.generations.empty()) out << "<p class=\"note\">No generation saved yet.</p>\n";
  Charts(out, charts, "search");
  std::vector<std::string> failures;
  for (const GenerationData& g : d.generations) {
    for (const std::string& f : g.failures) {
      failures.push_back("generation " + std::to_string(g.generation) + ", " + f);
    }
  }
  out << "<h3>Failed evaluations</h3>\n";
  if (failures.empty()) {
    out << "<p class=\"failures\">none</p>\n";
  } else {
    out << "<ul class=\"failures\">\n";
    for (const std::string& f : failures) out << "<li><code>" << HtmlEscape(f) << "</code></li>\n";
    out << "</ul>\n";
  }
  out << "</section>\n<section id=\"generalization\"><h2>Generalization</h2>\n";
  Charts(out, charts, "generalization");
  out << "</section>\n<section id=\"training\"><h2>Training diagnostics</h2>\n";
  if (!d.algorithms.empty() && !d.algorithms.front().details_phase.empty()) {
    out << "<p class=\"note\">From the "
        << (d.algorithms.front().details_phase == "validate" ? "meta-validation" : "meta-training")
        << " seeds' training runs.</p>\n";
  }
  Charts(out, charts, "training");
  out << "</section>\n<section id=\"algorithms\"><h2>Algorithms</h2>\n";
  const Graph warm_start = WarmStart(d.config.evolution.warm_start);
  for (size_t i = 0; i < d.algorithms.size(); ++i) out << RenderAlgorithmCard(d, i, warm_start);
  out << "</section>\n<section id=\"run\"><h2>Run</h2>\n<table class=\"run\">"
      << "<tr><th>ran with</th><td>metapg "
      << HtmlEscape(d.run_version.empty() ? "(not recorded)" : d.run_version)
      << "</td></tr><tr><th>report written by</th><td>metapg " << HtmlEscape(MetapgVersion())
      << "</td></tr><tr><th>config hash</th><td><code>" << HtmlEscape(d.config_hash)
      << "</code></td></tr><tr><th>summary</th><td>" << d.summary.generations << " generations, "
      << d.summary.children << " children (" << d.summary.cache_hits << " cache hits, "
      << d.summary.invalid << " invalid), " << d.summary.trained.total() << " meta-trained ("
      << d.summary.trained.diverged << " diverged, " << d.summary.trained.failed << " failed), "
      << d.summary.validated << " meta-validated</td></tr></table>\n<h3>Machines</h3>\n"
      << "<table class=\"machines\"><tr><th>host</th><th>cpu</th><th>cores</th><th>os</th></tr>\n";
  for (const json& m : d.machines) {
    out << "<tr>";
    for (const char* key : {"host", "cpu", "cores", "os"}) {
      out << "<td>"
          << HtmlEscape(m.contains(key)
                            ? (m[key].is_string() ? m[key].get<std::string>() : m[key].dump())
                            : "")
          << "</td>";
    }
    out << "</tr>\n";
  }
  if (d.machines.empty()) out << "<tr><td colspan=\"4\">not recorded</td></tr>\n";
  out << "</table>\n<h3>Config (resolved)</h3>\n<pre class=\"config\">" << HtmlEscape(d.config_toml)
      << "</pre>\n</section>\n</main>\n";

  json specs = json::array();
  for (const ChartSpec& c : charts) {
    specs.push_back({{"id", c.id}, {"title", c.title}, {"spec", c.spec}});
  }
  json algorithms = json::array();
  for (const AlgorithmData& a : d.algorithms) {
    algorithms.push_back({{"hash", a.hash}, {"label", a.label}});
  }
  out << "<script>" << ScriptSafe(assets.vega) << "</script>\n<script>"
      << ScriptSafe(assets.vega_lite) << "</script>\n<script>" << ScriptSafe(assets.vega_embed)
      << "</script>\n<script type=\"application/json\" id=\"metapg-charts\">"
      << JsonScriptSafe(specs) << "</script>\n"
      << "<script type=\"application/json\" id=\"metapg-algorithms\">" << JsonScriptSafe(algorithms)
      << "</script>\n<script>" << ScriptSafe(assets.script) << "</script>\n</body></html>\n";
  return out.str();
}

FailureTally WriteHtmlReport(ExperimentStore& store, const std::string& out_path,
                             const WebAssets& assets, const std::string& tuned_sac_dir,
                             const std::vector<std::string>& blend_dirs) {
  std::vector<BlendCurve> blends;  // before reading the store: a bad directory fails fast
  for (const std::string& dir : blend_dirs) blends.push_back(ReadBlendCurve(dir));
  ReportData data = ReadReportData(store);
  data.blends = std::move(blends);
  if (!tuned_sac_dir.empty()) {
    data.tuned_sac = ReadTuneDir(tuned_sac_dir);
    data.tuned_sac_dir = tuned_sac_dir;
  }
  const std::string html = RenderHtmlReport(data, BuildCharts(data), assets);
  const fs::path target(out_path);
  const fs::path temporary =
      target.parent_path() / (target.filename().string() + ".tmp" + std::to_string(getpid()));
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw InputError(temporary.string() + ": cannot write the report");
    out << html;
    if (!out.flush()) throw InputError(temporary.string() + ": cannot write the report");
  }
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) {
    fs::remove(temporary, error);
    throw InputError(out_path + ": cannot write the report");
  }
  return ScoreTableFailures(
      RunComparisonRows(data.pareto, data.tuned_sac, data.config.evolution.warm_start));
}

}  // namespace metapg
