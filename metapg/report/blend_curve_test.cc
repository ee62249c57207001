#include "metapg/report/blend_curve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "metapg/core/error.h"
#include "metapg/report/blend_charts.h"
#include "metapg/report/html_report.h"
#include "metapg/report/tiny_run_for_test.h"
#include "metapg/store/temp_dir_for_test.h"

namespace metapg {
namespace {

namespace fs = std::filesystem;

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string Header() { return std::string(kBlendCurveHeader) + "\n"; }

// The InputError's message ReadBlendCurve throws for this curve.csv, or "" when it reads.
std::string ReadError(const TempDirForTest& dir, const std::string& csv) {
  Write(dir.File("curve.csv"), csv);
  try {
    ReadBlendCurve(dir.File(""));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BlendCurveTest, ReadsWhatBlendWritesAndNamesWhatWasBlended) {
  TempDirForTest dir;
  Write(dir.File("curve.csv"), Header() +
                                   "0,aaaa,0.5,0.25,0.6,0.1,0.3,0.05,3,behind\n"
                                   "0.25,bbbb,0.7,0.5,0.75,0.05,0.55,0.05,3,on\n");
  BlendCurve curve = ReadBlendCurve(dir.File(""));
  ASSERT_EQ(curve.points.size(), 2u);
  EXPECT_EQ(curve.points[1].weight, "0.25");
  EXPECT_EQ(curve.points[1].hash, "bbbb");
  EXPECT_DOUBLE_EQ(curve.points[1].perf, 0.7);
  EXPECT_DOUBLE_EQ(curve.points[1].gen_std, 0.05);
  EXPECT_EQ(curve.points[1].seeds, 3);
  EXPECT_EQ(curve.a, "");  // no blend.json: nothing said about A and B
  Write(dir.File("blend.json"),
        R"({"a": "run@perf", "b": "sac", "run": "run", "config_hash": "c0ffee",
            "overrides": ["seeds=1,2"]})");
  curve = ReadBlendCurve(dir.File(""));
  EXPECT_EQ(curve.a, "run@perf");
  EXPECT_EQ(curve.b, "sac");
  EXPECT_EQ(curve.run, "run");
  EXPECT_EQ(curve.config_hash, "c0ffee");
  EXPECT_EQ(curve.overrides, std::vector<std::string>{"seeds=1,2"});
  Write(dir.File("blend.json"), R"({"overrides": "seeds=1"})");
  EXPECT_THROW(ReadBlendCurve(dir.File("")), InputError);
}

TEST(BlendCurveTest, ABadCurveNamesTheFileTheLineAndTheField) {
  TempDirForTest dir;
  try {
    ReadBlendCurve(dir.File("nothing"));
    ADD_FAILURE() << "read a directory without curve.csv";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("curve.csv: missing"), std::string::npos) << e.what();
  }
  EXPECT_NE(ReadError(dir, "w,h\n1,x\n").find("curve.csv line 1: expected the header"),
            std::string::npos);
  EXPECT_NE(ReadError(dir, Header()).find("no points"), std::string::npos);
  const std::string short_line = ReadError(dir, Header() + "0,aaaa,0.5\n");
  EXPECT_NE(short_line.find("curve.csv line 2: expected 10 comma-separated fields"),
            std::string::npos)
      << short_line;
  const std::string bad_number = ReadError(
      dir, Header() + "0,a,0.5,0.2,0.6,0.1,0.3,0.05,3,on\n1,b,0.5,x,0.6,0.1,0.3,0.05,3,on\n");
  EXPECT_NE(bad_number.find("line 3, field gen: expected a number, got 'x'"), std::string::npos)
      << bad_number;
  EXPECT_NE(ReadError(dir, Header() + "1.5,a,0.5,0.2,0.6,0.1,0.3,0.05,3,on\n").find("field weight"),
            std::string::npos);
  EXPECT_NE(ReadError(dir, Header() + "1,a,0.5,0.2,0.6,0.1,0.3,0.05,0,on\n").find("field seeds"),
            std::string::npos);
  Write(dir.File("blend.json"), "{not json");
  EXPECT_NE(
      ReadError(dir, Header() + "1,a,0.5,0.2,0.6,0.1,0.3,0.05,3,on\n").find("blend.json: not JSON"),
      std::string::npos);
}

TEST(BlendCurveTest, PlacesAPointAgainstTheFrontOnly) {
  std::vector<ParetoEntry> entries(3);
  entries[0].on_front = true;
  entries[0].validation.perf = 0.8, entries[0].validation.gen = 0.4;
  entries[1].on_front = true;
  entries[1].validation.perf = 0.5, entries[1].validation.gen = 0.7;
  entries[2].on_front = false;  // off the front: never counts
  entries[2].validation.perf = 0.1, entries[2].validation.gen = 0.1;
  EXPECT_EQ(PlaceAgainstFront(0.9, 0.45, entries), "beyond");
  EXPECT_EQ(PlaceAgainstFront(0.4, 0.3, entries), "behind");
  EXPECT_EQ(PlaceAgainstFront(0.6, 0.6, entries), "on");
  EXPECT_EQ(PlaceAgainstFront(0.8, 0.4, entries), "on");  // equal to a member: neither
  EXPECT_EQ(PlaceAgainstFront(0.15, 0.05, entries), "behind");
  // a front member's own graph is on the front, also when curve.csv rounded its scores up
  entries[0].functional_hash = "f00d";
  BlendCurvePoint member;
  member.hash = "f00d", member.perf = 0.8000001, member.gen = 0.4;
  EXPECT_EQ(PlaceAgainstFront(member, entries), "on");
  member.hash = "beef";
  EXPECT_EQ(PlaceAgainstFront(member, entries), "beyond");
}

TEST(BlendCurveTest, TheReportDrawsTheCurveOverTheFrontAndPlacesEachPoint) {
  TinyRunForTest run;
  ReportData data = ReadReportData(run.store());
  ASSERT_TRUE(data.validated);
  double best_perf = 0, best_gen = 0;
  for (const ParetoEntry& e : data.pareto) {
    if (!e.on_front) continue;
    best_perf = std::max(best_perf, e.validation.perf);
    best_gen = std::max(best_gen, e.validation.gen);
  }
  // no blend: no chart, and the report says how to make one
  std::string html = RenderHtmlReport(data, BuildCharts(data), {});
  EXPECT_EQ(html.find("id=\"chart-blends\""), std::string::npos);
  EXPECT_NE(html.find("metapg report DIR --blend BLEND_DIR"), std::string::npos);

  TempDirForTest dir;
  Write(dir.File("curve.csv"), Header() + "0,aaaa,-1,-1,0,0,0,0,2,x\n0.5,bbbb," +
                                   std::to_string(best_perf + 0.1) + "," +
                                   std::to_string(best_gen + 0.1) + ",1,0,1,0,2,x\n");
  Write(dir.File("blend.json"),
        R"({"a": "r@perf", "b": "sac", "run": "r", "config_hash": ")" + data.config_hash + "\"}");
  data.blends.push_back(ReadBlendCurve(dir.File("")));
  const std::vector<ChartSpec> blend_charts = BuildBlendCharts(data);
  ASSERT_EQ(blend_charts.size(), 1u);
  int curve_rows = 0;
  for (const auto& row : blend_charts[0].spec["data"]["values"]) {
    if (!row["curve"].get<bool>()) continue;
    ++curve_rows;
    // placed against the store's front now, not by the "x" curve.csv carries
    EXPECT_EQ(row["place"], row["w"] == "0" ? "behind" : "beyond") << row.dump();
  }
  EXPECT_EQ(curve_rows, 2);
  html = RenderHtmlReport(data, BuildCharts(data), {});
  EXPECT_NE(html.find("id=\"chart-blends\""), std::string::npos);
  EXPECT_NE(html.find("blend 1: r@perf (w) / sac (1 − w)"), std::string::npos);
  EXPECT_NE(html.find("scored exactly as this run's meta-validation"), std::string::npos);
  EXPECT_NE(html.find("<td>beyond</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>behind</td>"), std::string::npos);

  // a blend scored on another run's settings, or with overrides, says so
  data.blends[0].config_hash = "another";
  html = RenderHtmlReport(data, BuildCharts(data), {});
  EXPECT_NE(html.find("is not this run's: compare with care"), std::string::npos);
  data.blends[0].overrides = {"train.episodes=3", "seeds=7"};
  html = RenderHtmlReport(data, BuildCharts(data), {});
  EXPECT_NE(html.find("with overrides (<code>train.episodes=3, seeds=7</code>)"),
            std::string::npos);
}

}  // namespace
}  // namespace metapg
