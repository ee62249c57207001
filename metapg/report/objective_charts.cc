#include "metapg/report/objective_charts.h"

#include <array>

#include "metapg/report/chart_style.h"
#include "metapg/search/objective_set.h"

namespace metapg {
namespace {

using nlohmann::json;

json Row(const std::string& hash, const std::string& kind, const EvaluationRecord& v,
         const std::string& equations) {
  return {{"hash", hash},
          {"kind", kind},
          {"on_top", kind == "validated" ? 0 : 1},
          {"f_perf", v.perf},
          {"f_gen", v.gen},
          {"f_sample", SampleOf(v)},
          {"sample_mean", SampleMeanOf(v)},
          {"sample_std", SampleStdOf(v)},
          {"seeds", v.seeds},
          {"equations", equations}};
}

}  // namespace

std::optional<ChartSpec> ObjectiveProjectionsChart(const ReportData& data) {
  if (!data.validated || !HasSampleObjective(data.config)) return std::nullopt;
  json rows = json::array();
  for (size_t i = 0; i < data.pareto.size(); ++i) {
    const ParetoEntry& e = data.pareto[i];
    if (e.validation.status == EvaluationStatus::kFailed) continue;  // no score to draw
    const std::string kind = e.warm_start ? "warm start"
                             : e.on_front ? "Pareto front"
                                          : "validated";
    rows.push_back(Row(e.functional_hash, kind, e.validation, data.pareto_equations[i]));
  }
  json kinds = {"Pareto front", "validated", "warm start"};
  json colors = {"#e15759", "#9aa5b1", "#222222"};
  json shapes = {"circle", "circle", "square"};
  if (data.tuned_sac) {
    const auto add = [&](const char* kind, const std::optional<EvaluationRecord>& v) {
      if (!v || v->status == EvaluationStatus::kFailed) return;
      rows.push_back(Row("", kind, *v, "SAC, tuned: " + data.tuned_sac_dir));
    };
    add("tuned SAC: best performance", data.tuned_sac->result.best_perf_validation);
    add("tuned SAC: best generalizability", data.tuned_sac->result.best_gen_validation);
    kinds.insert(kinds.end(), {"tuned SAC: best performance", "tuned SAC: best generalizability"});
    colors.insert(colors.end(), {"#f28e2b", "#59a14f"});
    shapes.insert(shapes.end(), {"diamond", "triangle-up"});
  }
  const json color = KindScale(kinds, colors);
  const json shape = KindScale(kinds, shapes);
  const std::array<std::array<const char*, 4>, 3> pairs = {{
      {"f_perf", "f_perf (performance)", "f_gen", "f_gen (generalizability)"},
      {"f_perf", "f_perf (performance)", "f_sample", "f_sample (sample efficiency)"},
      {"f_gen", "f_gen (generalizability)", "f_sample", "f_sample (sample efficiency)"},
  }};
  json panels = json::array();
  for (const auto& [x_field, x_title, y_field, y_title] : pairs) {
    panels.push_back({{"width", 260},
                      {"height", 240},
                      {"mark", {{"type", "point"}, {"filled", true}, {"cursor", "pointer"}}},
                      {"encoding",
                       {{"x", FitnessAxis(x_field, x_title)},
                        {"y", FitnessAxis(y_field, y_title)},
                        {"size",
                         {{"condition", {{"test", "datum.kind != 'validated'"}, {"value", 140}}},
                          {"value", 50}}},
                        {"order", {{"field", "on_top"}}},
                        {"color", color},
                        {"shape", shape},
                        {"tooltip", json::array({{{"field", "hash"}},
                                                 {{"field", "kind"}},
                                                 {{"field", "f_perf"}, {"format", ".4f"}},
                                                 {{"field", "f_gen"}, {"format", ".4f"}},
                                                 {{"field", "f_sample"}, {"format", ".4f"}},
                                                 {{"field", "sample_mean"}, {"format", ".4f"}},
                                                 {{"field", "sample_std"}, {"format", ".4f"}},
                                                 {{"field", "equations"}}})}}}});
  }
  json spec = ChartBase("The three-objective front, projected");
  spec.erase("width");
  spec.erase("height");
  spec["data"] = {{"values", rows}};
  spec["hconcat"] = panels;
  return ChartSpec{
      "projections", "pareto", "Three objectives: pairwise projections",
      "Every meta-validated algorithm on its validation scores (stability-adjusted, mean − κ·std "
      "over seeds) in the three pairs of objectives. Red: Pareto-optimal in f_perf, f_gen and "
      "f_sample together, so a red point can sit behind others in one projection. f_sample is "
      "the normalized area under the training return curve (docs/CONFIG.md). Hover for scores "
      "and equations.",
      spec};
}

}  // namespace metapg
