#include "metapg/report/html_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "metapg/core/error.h"
#include "metapg/export/pytorch_export.h"
#include "metapg/fitness/candidate.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/graph/warm_start.h"
#include "metapg/report/algorithm_card.h"
#include "metapg/report/html_text.h"
#include "metapg/report/report_charts.h"
#include "metapg/report/tiny_run_for_test.h"
#include "metapg/search/comparison_table.h"
#include "metapg/search/evaluate_job.h"
#include "metapg/search/genome.h"

namespace metapg {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Stand-ins for the bundles: the test checks where they land, not what they do.
WebAssets FakeAssets() {
  WebAssets a;
  a.vega = "var vega = 1; // a string with </script> inside";
  a.vega_lite = "var vegaLite = 1;";
  a.vega_embed = "var vegaEmbed = 1;";
  a.script = "var report = 1;";
  a.style = "body { color: black; }";
  return a;
}

TEST(HtmlReportTest, HasEveryChartAndACardPerAlgorithmAndNothingFromTheNetwork) {
  TinyRunForTest run;
  const ReportData data = ReadReportData(run.store());
  const std::vector<ChartSpec> charts = BuildCharts(data);
  const std::string html = RenderHtmlReport(data, charts, FakeAssets());
  for (const ChartSpec& c : charts) {
    EXPECT_EQ(Count(html, "id=\"chart-" + c.id + "\""), 1) << c.id;
  }
  for (const AlgorithmData& a : data.algorithms) {
    EXPECT_EQ(Count(html, "data-card=\"" + a.hash + "\""), 1) << a.hash;
  }
  // every card draws its graph, offers its downloads and says how to retrain it
  EXPECT_EQ(Count(html, "<div class=\"card-graph\"><svg"),
            static_cast<int>(data.algorithms.size()));
  EXPECT_EQ(Count(html, "<a download="), 4 * static_cast<int>(data.algorithms.size()));
  EXPECT_EQ(Count(html, "text/x-python"), static_cast<int>(data.algorithms.size()));
  EXPECT_EQ(Count(html, "metapg train --graph"), static_cast<int>(data.algorithms.size()));
  // self-contained: no script or style is fetched
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  // the bundle's "</script>" cannot end its element: five scripts, data and code
  EXPECT_EQ(Count(html, "</script>"), 6);
  EXPECT_NE(html.find("<\\/script> inside"), std::string::npos);
  EXPECT_NE(html.find("pendulum_v1"), std::string::npos);
}

TEST(HtmlReportTest, ComparesWithTunedSacInThePapersTableAndBesideTheParetoSet) {
  TinyRunForTest run;
  ReportData data = ReadReportData(run.store());
  ASSERT_TRUE(data.validated);
  std::string html = RenderHtmlReport(data, BuildCharts(data), FakeAssets());
  EXPECT_EQ(Count(html, "id=\"comparison\""), 1);
  EXPECT_NE(html.find("<td>warm-start SAC"), std::string::npos);
  EXPECT_EQ(html.find("SAC HPT"), std::string::npos);  // no tune given
  {  // a discrete run's table names its warm start by what it is (run_tables.h)
    ReportData dqn = data;
    dqn.config.evolution.warm_start = "dqn";
    const std::string dqn_html = RenderHtmlReport(dqn, BuildCharts(dqn), FakeAssets());
    EXPECT_NE(dqn_html.find("<td>warm-start DQN"), std::string::npos);
    EXPECT_EQ(dqn_html.find("<td>warm-start SAC"), std::string::npos);
  }

  // a tune's two validated configurations, as `metapg tune` stores them
  StoredTune tune;
  tune.config = run.config();
  EvaluationRecord perf;
  perf.perf = 0.61, perf.gen = 0.42, perf.perf_mean = 0.65, perf.perf_std = 0.04, perf.seeds = 4;
  EvaluationRecord gen = perf;
  gen.gen_mean = 0.73, gen.gen_std = 0.02, gen.gen = 0.71;
  tune.result.best_perf_validation = perf;
  tune.result.best_gen_validation = gen;
  tune.result.complete = true;
  data.tuned_sac = tune;
  data.tuned_sac_dir = "runs/sac-tune";
  const std::vector<ChartSpec> charts = BuildCharts(data);
  html = RenderHtmlReport(data, charts, FakeAssets());
  EXPECT_NE(html.find("<td>SAC HPT Perf</td><td>" + FormatMeanSem(PerfMeanSem(perf))),
            std::string::npos);
  EXPECT_NE(html.find("<td>SAC HPT Gen</td>"), std::string::npos);
  EXPECT_NE(html.find("runs/sac-tune"), std::string::npos);
  const nlohmann::json& rows = charts.front().spec["data"]["values"];
  ASSERT_EQ(charts.front().id, "pareto");
  int tuned = 0;
  for (const nlohmann::json& row : rows) {
    if (row["kind"] == "tuned SAC: best performance") {
      ++tuned;
      EXPECT_EQ(row["f_perf"], 0.61);
      EXPECT_EQ(row["hash"], "");  // no card to open
    }
    if (row["kind"] == "tuned SAC: best generalizability") {
      ++tuned;
      EXPECT_EQ(row["f_gen"], 0.71);
    }
  }
  EXPECT_EQ(tuned, 2);
}

// A failed evaluation's cells say so (the store's minimum fitness is no score), and a note
// gives the count and the first reason.
TEST(HtmlReportTest, FailedValidationsAreMarkedFailedNotScored) {
  TinyRunForTest run;
  ReportData data = ReadReportData(run.store());
  StoredTune tune;
  tune.config = run.config();
  EvaluationRecord perf;
  perf.perf_mean = 0.65, perf.perf_std = 0.04, perf.seeds = 4, perf.id = 1;
  EvaluationRecord failed;
  failed.status = EvaluationStatus::kFailed;
  failed.reason = "out of memory (limit 2048 MB, resident 2200 MB)";
  failed.seeds = 4, failed.id = 2;
  tune.result.best_perf_validation = perf;
  tune.result.best_gen_validation = failed;
  tune.result.complete = true;
  data.tuned_sac = tune;
  const std::string html = RenderHtmlReport(data, BuildCharts(data), FakeAssets());
  EXPECT_NE(html.find("<td>SAC HPT Gen</td><td class=\"failed\">failed</td><td "
                      "class=\"failed\">failed</td>"),
            std::string::npos);
  EXPECT_EQ(html.find("<td>SAC HPT Gen</td><td>0.000"), std::string::npos);
  EXPECT_NE(html.find("<b>Failed:</b> 1 of "), std::string::npos);
  EXPECT_NE(html.find("the first, SAC HPT Gen: out of memory (limit 2048 MB, resident 2200 MB)"),
            std::string::npos);
  // without failures, no note
  data.tuned_sac->result.best_gen_validation = perf;
  EXPECT_EQ(RenderHtmlReport(data, BuildCharts(data), FakeAssets()).find("<b>Failed:</b>"),
            std::string::npos);
}

TEST(HtmlReportTest, EachCardOffersItsLossesAsPytorchCode) {
  TinyRunForTest run;
  const ReportData data = ReadReportData(run.store());
  ASSERT_FALSE(data.algorithms.empty());
  for (const AlgorithmData& a : data.algorithms) {
    const std::vector<Download> downloads = CardDownloads(a);
    int python = 0;
    for (const Download& d : downloads) {
      if (d.mime != "text/x-python") continue;
      ++python;
      EXPECT_EQ(d.file_name.substr(d.file_name.size() - 3), ".py") << d.file_name;
      // the module names the graph file the card offers beside it
      EXPECT_EQ(d.text, ExportPytorch(a.graph, {.source = downloads.front().file_name}));
    }
    EXPECT_EQ(python, 1) << a.hash;
  }
}

// A discrete run's cards offer the module too, with the categorical interface
// (docs/EXPORT.md): the warm start's, and an evolved DQN loss's.
TEST(HtmlReportTest, ADiscreteCardOffersItsLossesAsPytorchCode) {
  for (const char* name : {"sac_discrete", "dqn_reg"}) {
    AlgorithmData a;
    a.hash = "0123456789abcdef";
    a.warm_start = std::string(name) == "sac_discrete";
    a.graph = WarmStart(name);
    const std::vector<Download> downloads = CardDownloads(a);
    ASSERT_EQ(downloads.size(), 4u) << name;
    const Download& python = downloads.back();
    EXPECT_EQ(python.mime, "text/x-python") << name;
    EXPECT_EQ(python.file_name,
              std::string(a.warm_start ? "warm_start_" : "algorithm_") + "0123456789ab.py");
    EXPECT_EQ(python.text, ExportPytorch(a.graph, {.source = downloads.front().file_name}));
    EXPECT_NE(python.text.find("policy(states) -> [batch, n]: the logits"), std::string::npos)
        << name;
  }
}

// An on-policy run's card (PPO's graph) offers no module, rather than failing the report.
TEST(HtmlReportTest, AnOnPolicyCardOffersNoPytorchModule) {
  AlgorithmData a;
  a.hash = "0123456789abcdef";
  a.warm_start = true;
  a.graph = WarmStart("ppo");
  const std::vector<Download> downloads = CardDownloads(a);
  ASSERT_EQ(downloads.size(), 3u);
  for (const Download& d : downloads) EXPECT_NE(d.mime, "text/x-python") << d.file_name;
}

// The rollout trainer writes a record per iteration, not per episode (issue 24): the training
// charts say which.
TEST(HtmlReportTest, TrainingChartsNameTheirRecordsByTheFamily) {
  TinyRunForTest run;
  ReportData data = ReadReportData(run.store());
  auto captions = [](const ReportData& d) {
    std::vector<std::string> out;
    for (const ChartSpec& c : BuildCharts(d)) {
      if (c.section == "training") out.push_back(c.caption);
    }
    return out;
  };
  const std::vector<std::string> off_policy = captions(data);
  ASSERT_FALSE(off_policy.empty());
  for (const std::string& c : off_policy) {
    EXPECT_NE(c.find(" per training episode: "), std::string::npos) << c;
  }
  data.config.training.train.trainer = TrainerFamily::kOnPolicy;
  const std::vector<std::string> on_policy = captions(data);
  ASSERT_EQ(on_policy.size(), off_policy.size());
  for (const std::string& c : on_policy) {
    EXPECT_NE(c.find(" per rollout iteration "), std::string::npos) << c;
    EXPECT_EQ(c.find("episode:"), std::string::npos) << c;
  }
}

TEST(HtmlReportTest, TheRetrainCommandRepeatsTheRunsSettings) {
  TinyRunForTest run;
  const ReportData data = ReadReportData(run.store());
  const std::string command = RetrainCommand(data, "graph.json");
  EXPECT_EQ(command.rfind("metapg train --graph graph.json --env pendulum_v1 --preset quick", 0),
            0u)
      << command;
  // the seeds meta-validation trained: derived from the listed 100, 101
  const std::string seeds =
      GetSetting(PhaseOptions(run.config(), EvaluationPhase::kValidate), "seeds");
  EXPECT_NE(command.find("--seeds " + seeds + " "), std::string::npos) << command;
  EXPECT_NE(command.find("--set env.episode_length=50"), std::string::npos) << command;
  EXPECT_NE(command.find("--set train.episodes=3"), std::string::npos) << command;
  EXPECT_EQ(command.find("threads"), std::string::npos) << command;
}

// What `metapg train` does with the card's command line: the preset, then --seeds and each
// --set in order (apps/metapg/train_command.cc).
CandidateOptions OptionsOfRetrainCommand(const std::string& command) {
  std::istringstream words(command);
  std::string word, preset, env;
  std::vector<std::pair<std::string, std::string>> settings;
  while (words >> word) {
    std::string value;
    if (word == "--preset") words >> preset;
    if (word == "--env") words >> env;
    if (word == "--seeds" && words >> value) settings.emplace_back("seeds", value);
    if (word == "--set" && words >> value) {
      const size_t eq = value.find('=');
      settings.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    }
  }
  CandidateOptions options = PresetOptions(preset, env);
  for (const auto& [key, value] : settings) ApplySetting(options, key, value);
  return options;
}

TEST(HtmlReportTest, TheRetrainCommandRepeatsTheCardsScores) {
  TinyRunForTest run;
  const ReportData data = ReadReportData(run.store());
  ASSERT_TRUE(data.validated);
  const AlgorithmData& warm_start = data.algorithms.front();
  ASSERT_TRUE(warm_start.warm_start && warm_start.validation);
  const CandidateOptions options = OptionsOfRetrainCommand(RetrainCommand(data, "graph.json"));
  const CandidateResult result = EvaluateCandidate(warm_start.graph, options);
  EXPECT_EQ(result.fitness.perf, warm_start.validation->perf);
  EXPECT_EQ(result.fitness.gen, warm_start.validation->gen);
}

TEST(HtmlReportTest, AGenomeRunsCardsShowTheSettingsAndTheirRetrainCommandRepeatsTheScores) {
  TinyRunForTest run(TinyGenomeExperimentConfig());
  const ReportData data = ReadReportData(run.store());
  ASSERT_TRUE(data.validated);
  const std::string html = RenderHtmlReport(data, BuildCharts(data), FakeAssets());
  EXPECT_EQ(Count(html, "<h4>Training settings</h4>"), static_cast<int>(data.algorithms.size()));
  int checked = 0;
  for (const AlgorithmData& a : data.algorithms) {
    ASSERT_EQ(a.settings.size(), 2u) << a.hash;
    EXPECT_NE(html.find(HtmlEscape(GenomeSettingsLines(a.settings))), std::string::npos);
    if (!a.validation || a.validation->status == EvaluationStatus::kFailed) continue;
    const std::string file = (a.warm_start ? std::string("warm_start") : "algorithm") + "_" +
                             a.hash.substr(0, 12) + ".json";
    const std::string command = RetrainCommand(data, file, a.settings);
    // the card's own command, with this algorithm's settings
    EXPECT_NE(html.find(HtmlEscape(command)), std::string::npos) << command;
    if (a.settings == InitialGenomeValues(data.config) && checked > 0) continue;
    const CandidateResult result = EvaluateCandidate(a.graph, OptionsOfRetrainCommand(command));
    EXPECT_EQ(result.fitness.perf, a.validation->perf) << command;
    EXPECT_EQ(result.fitness.gen, a.validation->gen) << command;
    ++checked;
  }
  EXPECT_GE(checked, 1);
}

TEST(HtmlReportTest, WritesTheFileWholeAndLeavesNoTemporary) {
  TinyRunForTest run;
  const std::string out = run.File("report.html");
  {
    std::ofstream old(out);
    old << "an older report";
  }
  WriteHtmlReport(run.store(), out, FakeAssets());
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str().rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(text.str().find("</html>"), std::string::npos);
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(out).parent_path())) {
    ++files;
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  EXPECT_GE(files, 2);
}

TEST(HtmlReportTest, MissingBundlesAreAnInputErrorSayingHowToInstallThem) {
  TempDirForTest dir;
  try {
    LoadWebAssets(dir.File("web"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("vega.min.js"), std::string::npos) << message;
    EXPECT_NE(message.find("npm ci"), std::string::npos) << message;
    EXPECT_NE(message.find("scripts/install-deps"), std::string::npos) << message;
  }
}

TEST(HtmlReportTest, TheSourceTreesWebFolderHasEverything) {
  // scripts/install-deps ran `npm ci` there (the build and the CLI rely on it)
  const WebAssets assets = LoadWebAssets(WebDir());
  EXPECT_GT(assets.vega.size(), 100000u);
  EXPECT_NE(assets.script.find("vegaEmbed"), std::string::npos);
}

}  // namespace
}  // namespace metapg
