#include "metapg/report/objective_charts.h"

#include <gtest/gtest.h>

#include "metapg/report/html_report.h"
#include "metapg/report/tiny_run_for_test.h"
#include "metapg/search/objective_set.h"

namespace metapg {
namespace {

ExperimentConfig ThreeObjectives() {
  ExperimentConfig config = TinyExperimentConfig();
  config.evolution.objectives = {"perf", "gen", "sample"};
  config.evolution.validate = "all";
  return config;
}

WebAssets FakeAssets() {
  WebAssets a;
  a.vega = a.vega_lite = a.vega_embed = a.script = a.style = "";
  return a;
}

TEST(ObjectiveChartsTest, AThreeObjectiveRunDrawsTheThreeProjectionsOfItsFront) {
  TinyRunForTest run(ThreeObjectives());
  const ReportData data = ReadReportData(run.store());
  ASSERT_TRUE(HasSampleObjective(data.config));  // read back from the store's config
  const std::optional<ChartSpec> chart = ObjectiveProjectionsChart(data);
  ASSERT_TRUE(chart);
  EXPECT_EQ(chart->section, "pareto");
  const nlohmann::json& spec = chart->spec;
  ASSERT_EQ(spec["hconcat"].size(), 3u);
  std::vector<std::pair<std::string, std::string>> axes;
  for (const nlohmann::json& panel : spec["hconcat"]) {
    axes.emplace_back(panel["encoding"]["x"]["field"], panel["encoding"]["y"]["field"]);
  }
  EXPECT_EQ(axes, (std::vector<std::pair<std::string, std::string>>{
                      {"f_perf", "f_gen"}, {"f_perf", "f_sample"}, {"f_gen", "f_sample"}}));
  // one point per validated algorithm, its f_sample the stored one, the front flagged as the
  // run's three-objective Results() flag it
  const nlohmann::json& rows = spec["data"]["values"];
  ASSERT_EQ(rows.size(), data.pareto.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i]["hash"], data.pareto[i].functional_hash);
    EXPECT_EQ(rows[i]["f_sample"].get<double>(), SampleOf(data.pareto[i].validation));
    EXPECT_EQ(rows[i]["kind"] == "Pareto front",
              data.pareto[i].on_front && !data.pareto[i].warm_start);
  }
  bool charted = false;
  for (const ChartSpec& c : BuildCharts(data)) charted = charted || c.id == "projections";
  EXPECT_TRUE(charted);
  // the tables gain the column
  const std::string html = RenderHtmlReport(data, BuildCharts(data), FakeAssets());
  EXPECT_NE(html.find("<th>f_gen</th><th>f_sample</th>"), std::string::npos);
  // the search's generations are ranked in three objectives too
  ASSERT_FALSE(data.generations.empty());
  for (const GenerationData& g : data.generations) {
    for (const Objectives& p : g.parents) EXPECT_EQ(p.size(), 3u);
  }
}

TEST(ObjectiveChartsTest, ATwoObjectiveRunHasNoProjectionsAndNoColumn) {
  TinyRunForTest run;
  const ReportData data = ReadReportData(run.store());
  EXPECT_FALSE(ObjectiveProjectionsChart(data));
  for (const ChartSpec& c : BuildCharts(data)) EXPECT_NE(c.id, "projections");
  const std::string html = RenderHtmlReport(data, BuildCharts(data), FakeAssets());
  EXPECT_EQ(html.find("<th>f_sample</th>"), std::string::npos);
}

}  // namespace
}  // namespace metapg
