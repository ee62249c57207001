#include "metapg/report/blend_charts.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "metapg/report/blend_curve.h"
#include "metapg/report/chart_style.h"
#include "metapg/report/html_text.h"

namespace metapg {
namespace {

using nlohmann::json;

// Curves after the run's own kinds, in Tableau 10's remaining colours.
const char* const kCurveColors[] = {"#4e79a7", "#f28e2b", "#59a14f", "#b07aa1",
                                    "#76b7b2", "#edc948", "#ff9da7", "#9c755f"};

std::string CurveLabel(const BlendCurve& c, size_t index) {
  const std::string number = "blend " + std::to_string(index + 1);
  if (c.a.empty()) return number + " (" + c.dir + ")";
  return number + ": " + c.a + " (w) / " + c.b + " (1 − w)";
}

// JSON has no NaN: a diverged blend's score is drawn nowhere and listed in the table
json Finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

}  // namespace

std::vector<ChartSpec> BuildBlendCharts(const ReportData& data) {
  if (!data.validated || data.blends.empty()) return {};
  json rows = json::array();
  json kinds = {"Pareto front", "validated", "warm start"};
  json colors = {"#e15759", "#9aa5b1", "#222222"};
  for (const ParetoEntry& e : data.pareto) {
    if (e.validation.status == EvaluationStatus::kFailed) continue;
    rows.push_back({{"kind", e.warm_start ? "warm start"
                             : e.on_front ? "Pareto front"
                                          : "validated"},
                    {"curve", false},
                    {"hash", e.functional_hash},
                    {"f_perf", e.validation.perf},
                    {"f_gen", e.validation.gen}});
  }
  for (size_t i = 0; i < data.blends.size(); ++i) {
    const BlendCurve& c = data.blends[i];
    const std::string label = CurveLabel(c, i);
    kinds.push_back(label);
    colors.push_back(kCurveColors[i % (sizeof kCurveColors / sizeof kCurveColors[0])]);
    for (const BlendCurvePoint& p : c.points) {
      if (!std::isfinite(p.perf) || !std::isfinite(p.gen)) continue;
      rows.push_back({{"kind", label},
                      {"curve", true},
                      {"hash", p.hash},
                      {"w", p.weight},
                      {"weight", std::strtod(p.weight.c_str(), nullptr)},
                      {"f_perf", Finite(p.perf)},
                      {"f_gen", Finite(p.gen)},
                      {"perf_mean", Finite(p.perf_mean)},
                      {"perf_std", Finite(p.perf_std)},
                      {"gen_mean", Finite(p.gen_mean)},
                      {"gen_std", Finite(p.gen_std)},
                      {"place", PlaceAgainstFront(p, data.pareto)}});
    }
  }
  const json color = KindScale(kinds, colors);
  const json x = PerfAxis();
  const json y = GenAxis();
  json spec = ChartBase("Blended losses over the validated Pareto set", 580, 400);
  spec["data"] = {{"values", rows}};
  spec["layer"] = json::array(
      {{{"transform", {{{"filter", "!datum.curve"}}}},
        {"mark", {{"type", "point"}, {"filled", true}, {"opacity", 0.8}}},
        {"encoding",
         {{"x", x},
          {"y", y},
          {"color", color},
          {"size",
           {{"condition", {{"test", "datum.kind != 'validated'"}, {"value", 150}}}, {"value", 50}}},
          {"tooltip", json::array({{{"field", "hash"}},
                                   {{"field", "kind"}},
                                   {{"field", "f_perf"}, {"format", ".4f"}},
                                   {{"field", "f_gen"}, {"format", ".4f"}}})}}}},
       // each curve in the order of its weight, so it runs from B (w = 0) to A (w = 1)
       {{"transform", {{{"filter", "datum.curve"}}}},
        {"mark", {{"type", "line"}, {"point", {{"filled", true}, {"size", 70}}}}},
        {"encoding",
         {{"x", x},
          {"y", y},
          {"color", color},
          {"order", {{"field", "weight"}, {"type", "quantitative"}}},
          {"tooltip", json::array({{{"field", "kind"}},
                                   {{"field", "w"}, {"title", "w (weight of A)"}},
                                   {{"field", "hash"}},
                                   {{"field", "f_perf"}, {"format", ".4f"}},
                                   {{"field", "f_gen"}, {"format", ".4f"}},
                                   {{"field", "perf_mean"}, {"format", ".4f"}},
                                   {{"field", "perf_std"}, {"format", ".4f"}},
                                   {{"field", "gen_mean"}, {"format", ".4f"}},
                                   {{"field", "gen_std"}, {"format", ".4f"}},
                                   {{"field", "place"}, {"title", "against the front"}}})}}}},
       {{"transform", {{{"filter", "datum.curve"}}}},
        {"mark", {{"type", "text"}, {"dx", 8}, {"dy", -8}, {"fontSize", 11}}},
        {"encoding", {{"x", x}, {"y", y}, {"text", {{"field", "w"}}}, {"color", color}}}}});
  return {{"blends", "blends", "Blended losses",
           "Each curve is one `metapg blend A B`: the graph w·L_A + (1 − w)·L_B for each "
           "weight w (the label at each point), trained and scored on the validation seeds, "
           "drawn over the run's meta-validated algorithms (stability-adjusted scores). A "
           "point beyond the red front dominates a member of it; one behind is dominated.",
           spec}};
}

std::string BlendTables(const ReportData& data) {
  std::ostringstream out;
  for (size_t i = 0; i < data.blends.size(); ++i) {
    const BlendCurve& c = data.blends[i];
    out << "<h4>" << HtmlEscape(CurveLabel(c, i)) << "</h4>\n<p class=\"note\"><code>"
        << HtmlEscape(c.dir) << "</code>: ";
    if (c.run.empty() && c.a.empty()) {
      out << "no blend.json (written by an older metapg), so what was blended and on which "
             "settings is not recorded.";
    } else if (c.run.empty()) {
      out << "two graph files, scored on a preset's settings and seeds, not on this run's "
             "meta-validation.";
    } else if (!c.overrides.empty()) {
      std::string list;
      for (const std::string& o : c.overrides) list += (list.empty() ? "" : ", ") + o;
      out << "scored on the settings of <code>" << HtmlEscape(c.run)
          << "</code> with overrides (<code>" << HtmlEscape(list)
          << "</code>): not the scores its meta-validation would give.";
    } else if (!c.config_hash.empty() && c.config_hash != data.config_hash) {
      out << "scored with the settings and validation seeds of <code>" << HtmlEscape(c.run)
          << "</code>, whose config hash (" << HtmlEscape(c.config_hash)
          << ") is not this run's: compare with care.";
    } else {
      out << "scored exactly as this run's meta-validation scores (its settings and "
             "validation seeds).";
    }
    out << "</p>\n<table class=\"blend\"><tr><th>w (A)</th><th>hash</th><th>f_perf</th>"
           "<th>f_gen</th><th>perf mean ± std</th><th>gen mean ± std</th><th>seeds</th>"
           "<th>against the front</th></tr>\n";
    for (const BlendCurvePoint& p : c.points) {
      const bool scored = std::isfinite(p.perf) && std::isfinite(p.gen);
      out << "<tr><td>" << HtmlEscape(p.weight) << "</td><td><code>" << HtmlEscape(p.hash)
          << "</code></td><td>" << Fixed(p.perf) << "</td><td>" << Fixed(p.gen) << "</td><td>"
          << Fixed(p.perf_mean) << " ± " << Fixed(p.perf_std) << "</td><td>" << Fixed(p.gen_mean)
          << " ± " << Fixed(p.gen_std) << "</td><td>" << p.seeds << "</td><td>"
          << (scored ? PlaceAgainstFront(p, data.pareto) : "not scored (diverged)")
          << "</td></tr>\n";
    }
    out << "</table>\n";
  }
  return out.str();
}

}  // namespace metapg
