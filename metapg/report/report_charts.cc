#include "metapg/report/report_charts.h"

#include <algorithm>

#include "metapg/report/blend_charts.h"
#include "metapg/report/chart_style.h"
#include "metapg/report/objective_charts.h"
#include "metapg/report/search_charts.h"

namespace metapg {
namespace {

using nlohmann::json;

// the warm start in near-black, then Tableau 10
const std::vector<std::string> kPalette = {"#222222", "#4e79a7", "#f28e2b", "#e15759",
                                           "#76b7b2", "#59a14f", "#edc948", "#b07aa1",
                                           "#ff9da7", "#9c755f", "#bab0ac"};

// A colour per algorithm of the cards, the same in every chart.
json AlgorithmColor(const ReportData& data) {
  json domain = json::array(), range = json::array();
  for (size_t i = 0; i < data.algorithms.size(); ++i) {
    domain.push_back(data.algorithms[i].label);
    range.push_back(metapg::AlgorithmColor(i));
  }
  return {{"field", "algorithm"},
          {"type", "nominal"},
          {"title", "algorithm"},
          {"scale", {{"domain", domain}, {"range", range}}}};
}

ChartSpec ParetoChart(const ReportData& data) {
  json rows = json::array();
  for (size_t i = 0; i < data.pareto.size(); ++i) {
    const ParetoEntry& e = data.pareto[i];
    const EvaluationRecord& v = e.validation;
    if (v.status == EvaluationStatus::kFailed) continue;  // no score to draw (its card says so)
    const std::string kind = e.warm_start ? "warm start"
                             : e.on_front ? "Pareto front"
                                          : "validated";
    rows.push_back({{"hash", e.functional_hash},
                    {"kind", kind},
                    {"on_front", e.on_front},
                    {"on_top", kind == "validated" ? 0 : 1},
                    {"f_perf", v.perf},
                    {"f_gen", v.gen},
                    {"perf_mean", v.perf_mean},
                    {"perf_std", v.perf_std},
                    {"gen_mean", v.gen_mean},
                    {"gen_std", v.gen_std},
                    {"perf_lo", v.perf_mean - v.perf_std},
                    {"perf_hi", v.perf_mean + v.perf_std},
                    {"gen_lo", v.gen_mean - v.gen_std},
                    {"gen_hi", v.gen_mean + v.gen_std},
                    {"train_perf", e.train.perf},
                    {"train_gen", e.train.gen},
                    {"seeds", v.seeds},
                    {"equations", data.pareto_equations[i]}});
  }
  json kinds = {"Pareto front", "validated", "warm start"};
  json colors = {"#e15759", "#9aa5b1", "#222222"};
  json shapes = {"circle", "circle", "square"};
  if (data.tuned_sac) {
    // no hash: a tuned configuration has no card to open
    const auto add = [&](const char* kind, const std::optional<EvaluationRecord>& v) {
      if (!v || v->status == EvaluationStatus::kFailed) return;  // no score to draw
      rows.push_back({{"hash", ""},
                      {"kind", kind},
                      {"on_front", false},
                      {"on_top", 1},
                      {"f_perf", v->perf},
                      {"f_gen", v->gen},
                      {"perf_mean", v->perf_mean},
                      {"perf_std", v->perf_std},
                      {"gen_mean", v->gen_mean},
                      {"gen_std", v->gen_std},
                      {"perf_lo", v->perf_mean - v->perf_std},
                      {"perf_hi", v->perf_mean + v->perf_std},
                      {"gen_lo", v->gen_mean - v->gen_std},
                      {"gen_hi", v->gen_mean + v->gen_std},
                      {"seeds", v->seeds},
                      {"equations", "SAC, tuned: " + data.tuned_sac_dir}});
    };
    add("tuned SAC: best performance", data.tuned_sac->result.best_perf_validation);
    add("tuned SAC: best generalizability", data.tuned_sac->result.best_gen_validation);
    kinds.insert(kinds.end(), {"tuned SAC: best performance", "tuned SAC: best generalizability"});
    colors.insert(colors.end(), {"#f28e2b", "#59a14f"});
    shapes.insert(shapes.end(), {"diamond", "triangle-up"});
  }
  const json kind_color = KindScale(kinds, colors);
  const json x = PerfAxis();
  const json y = GenAxis();
  json spec = ChartBase("Meta-validated algorithms", 580, 400);
  spec["data"] = {{"values", rows}};
  const json mean_x = {{"field", "perf_mean"}, {"type", "quantitative"}};
  const json mean_y = {{"field", "gen_mean"}, {"type", "quantitative"}};
  spec["layer"] = json::array(
      {{{"mark", {{"type", "rule"}, {"opacity", 0.5}}},
        {"encoding",
         {{"x", {{"field", "perf_lo"}, {"type", "quantitative"}}},
          {"x2", {{"field", "perf_hi"}}},
          {"y", mean_y},
          {"color", kind_color}}}},
       {{"mark", {{"type", "rule"}, {"opacity", 0.5}}},
        {"encoding",
         {{"y", {{"field", "gen_lo"}, {"type", "quantitative"}}},
          {"y2", {{"field", "gen_hi"}}},
          {"x", mean_x},
          {"color", kind_color}}}},
       // the mean over seeds joined to the stability-adjusted score it yields
       {{"mark", {{"type", "rule"}, {"opacity", 0.35}, {"strokeDash", {2, 2}}}},
        {"encoding",
         {{"x", mean_x},
          {"y", mean_y},
          {"x2", {{"field", "f_perf"}}},
          {"y2", {{"field", "f_gen"}}},
          {"color", kind_color}}}},
       {{"mark", {{"type", "point"}, {"filled", false}, {"size", 40}, {"opacity", 0.6}}},
        {"encoding", {{"x", mean_x}, {"y", mean_y}, {"color", kind_color}}}},
       {{"transform", {{{"filter", "datum.on_front"}}}},
        {"mark", {{"type", "line"}, {"color", "#e15759"}, {"strokeDash", {4, 3}}}},
        {"encoding", {{"x", x}, {"y", y}, {"order", {{"field", "f_perf"}}}}}},
       {{"mark", {{"type", "point"}, {"filled", true}, {"cursor", "pointer"}}},
        {"encoding",
         {{"x", x},
          {"y", y},
          {"size",
           {{"condition", {{"test", "datum.kind != 'validated'"}, {"value", 150}}}, {"value", 60}}},
          {"order", {{"field", "on_top"}}},
          {"color", kind_color},
          {"shape", KindScale(kinds, shapes)},
          {"tooltip", json::array({{{"field", "hash"}},
                                   {{"field", "kind"}},
                                   {{"field", "f_perf"}, {"format", ".4f"}},
                                   {{"field", "f_gen"}, {"format", ".4f"}},
                                   {{"field", "perf_mean"}, {"format", ".4f"}},
                                   {{"field", "perf_std"}, {"format", ".4f"}},
                                   {{"field", "gen_mean"}, {"format", ".4f"}},
                                   {{"field", "gen_std"}, {"format", ".4f"}},
                                   {{"field", "equations"}}})}}}}});
  return {"pareto", "pareto", "Validated Pareto set",
          "Every meta-validated algorithm on the validation seeds. Filled points: the "
          "stability-adjusted scores (mean − κ·std over seeds); hollow circles with bars: the "
          "mean ± std over seeds, joined to the score by a dotted line; the dashed line joins "
          "the front. Hover for hash, scores and equations; click a front point or "
          "the warm start to open its card. With a tune of SAC (metapg report --tune), its "
          "best-performance and best-generalizability configurations are drawn beside them.",
          spec};
}

ChartSpec SweepChart(const ReportData& data, const SweepInfo& sweep) {
  json rows = json::array();
  for (const AlgorithmData& a : data.algorithms) {
    for (const ConfigReturn& c : a.details.configs) {
      if (c.sweep != sweep.name) continue;
      rows.push_back({{"algorithm", a.label},
                      {"value", c.value},
                      {"mean_return", c.mean_return},
                      {"hash", a.hash}});
    }
  }
  double low = 0, high = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    const double v = rows[k]["value"].get<double>();
    low = k == 0 ? v : std::min(low, v);
    high = k == 0 ? v : std::max(high, v);
  }
  // multiplicative sweeps (0.1 to 10 times the training value) read best on a log axis
  const bool log = low > 0 && high >= 10 * low;
  const std::string title = sweep.name == sweep.param
                                ? "Return against " + sweep.param
                                : "Return against " + sweep.param + " (" + sweep.name + ")";
  json spec = ChartBase(title);
  const json x = {{"field", "value"},
                  {"type", "quantitative"},
                  {"title", sweep.param + (log ? " (log scale)" : "")},
                  {"scale", log ? json{{"type", "log"}} : json{{"zero", false}}}};
  spec["layer"] = json::array(
      {{{"data", {{"values", rows}}},
        {"mark", {{"type", "line"}, {"point", true}, {"tooltip", true}}},
        {"encoding",
         {{"x", x},
          {"y",
           {{"field", "mean_return"},
            {"type", "quantitative"},
            {"title", "mean evaluation return"}}},
          {"color", AlgorithmColor(data)}}}},
       {{"data",
         {{"values", json::array({{{"value", sweep.training_value}, {"label", "training"}}})}}},
        {"mark", {{"type", "rule"}, {"strokeDash", {5, 4}}, {"color", "#666666"}}},
        {"encoding", {{"x", x}}}},
       {{"data",
         {{"values", json::array({{{"value", sweep.training_value}, {"label", "training"}}})}}},
        {"mark", {{"type", "text"}, {"align", "left"}, {"dx", 4}, {"y", 8}, {"color", "#666666"}}},
        {"encoding", {{"x", x}, {"text", {{"field", "label"}}}}}}});
  return {"sweep-" + sweep.name, "generalization", sweep.param,
          "Mean evaluation return over seeds and episodes as " + sweep.param +
              " varies, the other parameters at their training values; the dashed line marks "
              "the training configuration.",
          spec};
}

struct Metric {
  const char* id;
  const char* title;
  double EpisodePoint::*field;
};

ChartSpec TrainingChart(const ReportData& data, const Metric& metric) {
  json rows = json::array();
  for (const AlgorithmData& a : data.algorithms) {
    size_t longest = 0;
    for (const SeedSeries& s : a.details.series) {
      longest = std::max(longest, s.episodes.size());
      for (const EpisodePoint& e : s.episodes) {
        rows.push_back({{"algorithm", a.label},
                        {"line", a.label + " seed " + std::to_string(s.seed)},
                        {"kind", "seed"},
                        {"env_steps", e.env_steps},
                        {"value", e.*metric.field}});
      }
    }
    // the mean over the seeds that reached each episode (a diverged seed stops early)
    for (size_t k = 0; k < longest; ++k) {
      double sum = 0;
      int n = 0;
      int64_t steps = 0;
      for (const SeedSeries& s : a.details.series) {
        if (k >= s.episodes.size()) continue;
        sum += s.episodes[k].*metric.field;
        steps = s.episodes[k].env_steps;
        ++n;
      }
      rows.push_back({{"algorithm", a.label},
                      {"line", a.label + " mean"},
                      {"kind", "mean"},
                      {"env_steps", steps},
                      {"value", sum / n}});
    }
  }
  json spec = ChartBase(metric.title);
  json seed_color = AlgorithmColor(data);
  seed_color["legend"] = nullptr;  // the legend shows the thick mean lines
  spec["data"] = {{"values", rows}};
  const json x = {{"field", "env_steps"}, {"type", "quantitative"}, {"title", "environment steps"}};
  const json y = {{"field", "value"},
                  {"type", "quantitative"},
                  {"title", metric.title},
                  {"scale", {{"zero", false}}}};
  spec["layer"] = json::array(
      {{{"transform", {{{"filter", "datum.kind == 'seed'"}}}},
        {"mark", {{"type", "line"}, {"strokeWidth", 1}, {"opacity", 0.3}}},
        {"encoding", {{"x", x}, {"y", y}, {"color", seed_color}, {"detail", {{"field", "line"}}}}}},
       {{"transform", {{{"filter", "datum.kind == 'mean'"}}}},
        {"mark", {{"type", "line"}, {"strokeWidth", 2.5}, {"tooltip", true}}},
        {"encoding",
         {{"x", x}, {"y", y}, {"color", AlgorithmColor(data)}, {"detail", {{"field", "line"}}}}}}});
  // the rollout trainer writes one record per iteration, its return the mean of the episodes
  // that iteration finished
  const char* per = data.config.training.train.trainer == TrainerFamily::kOnPolicy
                        ? " per rollout iteration (returns: the mean of the episodes it finished)"
                        : " per training episode";
  return {
      std::string("training-") + metric.id, "training", metric.title,
      std::string(metric.title) + per + ": thin lines per seed, thick lines the mean over seeds.",
      spec};
}

bool AnySeries(const ReportData& data) {
  return std::any_of(data.algorithms.begin(), data.algorithms.end(),
                     [](const AlgorithmData& a) { return !a.details.series.empty(); });
}

bool AnySweepReturn(const ReportData& data, const SweepInfo& sweep) {
  for (const AlgorithmData& a : data.algorithms) {
    for (const ConfigReturn& c : a.details.configs) {
      if (c.sweep == sweep.name) return true;
    }
  }
  return false;
}

}  // namespace

std::string AlgorithmColor(size_t index) { return kPalette[std::min(index, kPalette.size() - 1)]; }

std::vector<ChartSpec> BuildCharts(const ReportData& data) {
  std::vector<ChartSpec> charts;
  if (data.validated) charts.push_back(ParetoChart(data));
  if (std::optional<ChartSpec> projections = ObjectiveProjectionsChart(data)) {
    charts.push_back(std::move(*projections));
  }
  for (ChartSpec& c : BuildBlendCharts(data)) charts.push_back(std::move(c));
  for (ChartSpec& c : BuildSearchCharts(data)) charts.push_back(std::move(c));
  for (const SweepInfo& sweep : data.sweeps) {
    if (AnySweepReturn(data, sweep)) charts.push_back(SweepChart(data, sweep));
  }
  if (AnySeries(data)) {
    for (const Metric& m :
         {Metric{"return", "episode return", &EpisodePoint::episode_return},
          Metric{"entropy", "policy entropy", &EpisodePoint::policy_entropy},
          Metric{"grad-norm", "actor gradient norm", &EpisodePoint::policy_grad_norm}}) {
      charts.push_back(TrainingChart(data, m));
    }
  }
  return charts;
}

}  // namespace metapg
