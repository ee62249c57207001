#include "metapg/report/search_charts.h"

#include "metapg/report/chart_style.h"

namespace metapg {
namespace {

using nlohmann::json;

std::string StepLabel(const ReportData& data, const GenerationData& g) {
  std::string label = "g" + std::to_string(g.generation);
  if (data.config.evolution.repeats > 1) label = "r" + std::to_string(g.repeat + 1) + " " + label;
  return label;
}

ChartSpec GenerationFrontChart(const ReportData& data) {
  json rows = json::array();
  for (const GenerationData& g : data.generations) {
    for (size_t i = 0; i < g.parents.size(); ++i) {
      if (g.parents[i][0] == 0.0 && g.parents[i][1] == 0.0) continue;  // invalid or failed
      rows.push_back({{"step", StepLabel(data, g)},
                      {"generation", g.generation},
                      {"repeat", g.repeat + 1},
                      {"f_perf", g.parents[i][0]},
                      {"f_gen", g.parents[i][1]},
                      {"on_front", static_cast<bool>(g.on_front[i])}});
    }
  }
  const json color = {
      {"field", "generation"}, {"type", "ordinal"}, {"scale", {{"scheme", "viridis"}}}};
  const json x = {{"field", "f_perf"},
                  {"type", "quantitative"},
                  {"title", "f_perf (training)"},
                  {"scale", {{"zero", false}}}};
  const json y = {{"field", "f_gen"},
                  {"type", "quantitative"},
                  {"title", "f_gen (training)"},
                  {"scale", {{"zero", false}}}};
  json spec = ChartBase("Population and first front per generation");
  spec["data"] = {{"values", rows}};
  spec["layer"] = json::array(
      {{{"mark", {{"type", "point"}, {"filled", true}, {"opacity", 0.35}, {"size", 40}}},
        {"encoding",
         {{"x", x},
          {"y", y},
          {"color", color},
          {"tooltip", json::array({{{"field", "step"}},
                                   {{"field", "f_perf"}, {"format", ".4f"}},
                                   {{"field", "f_gen"}, {"format", ".4f"}}})}}}},
       {{"transform", {{{"filter", "datum.on_front"}}}},
        {"mark", {{"type", "line"}, {"point", true}, {"strokeWidth", 2}}},
        {"encoding",
         {{"x", x},
          {"y", y},
          {"color", color},
          {"detail", {{"field", "repeat"}}},
          {"order", {{"field", "f_perf"}}}}}}});
  return {"generation-fronts", "search", "Training front per generation",
          "The parents of each generation on their meta-training fitness; lines join each "
          "generation's first front. Parents scored 0, 0 (invalid, or failed on every attempt) "
          "are left out.",
          spec};
}

ChartSpec HypervolumeChart(const ReportData& data) {
  json rows = json::array();
  for (const GenerationData& g : data.generations) {
    rows.push_back({{"step", StepLabel(data, g)},
                    {"generation", g.generation},
                    {"repeat", "repeat " + std::to_string(g.repeat + 1)},
                    {"hypervolume", g.hypervolume}});
  }
  json spec = ChartBase("Hypervolume of the training front", 420, 260);
  spec["data"] = {{"values", rows}};
  spec["mark"] = {{"type", "line"}, {"point", {{"size", 60}}}};
  spec["encoding"] = {
      {"x",
       {{"field", "step"},
        {"type", "ordinal"},
        {"sort", nullptr},
        {"title", "generation"},
        {"axis", {{"labelAngle", 0}}}}},
      {"y", {{"field", "hypervolume"}, {"type", "quantitative"}, {"scale", {{"zero", false}}}}},
      {"color", {{"field", "repeat"}, {"type", "nominal"}}},
      {"tooltip",
       json::array({{{"field", "step"}}, {{"field", "hypervolume"}, {"format", ".4f"}}})}};
  return {"hypervolume", "search", "Hypervolume",
          "Hypervolume (reference point 0, 0) of each generation's first front on training "
          "fitness.",
          spec};
}

ChartSpec CountsChart(const ReportData& data) {
  json rows = json::array();
  for (const GenerationData& g : data.generations) {
    const std::pair<const char*, int> counts[] = {
        {"evaluations", g.evaluations}, {"cache hits", g.cache_hits},       {"invalid", g.invalid},
        {"diverged", g.diverged},       {"early stopped", g.early_stopped}, {"failed", g.failed}};
    for (const auto& [what, count] : counts) {
      rows.push_back({{"step", StepLabel(data, g)}, {"what", what}, {"count", count}});
    }
  }
  json spec = ChartBase("Children and evaluations per generation", 520, 260);
  spec["data"] = {{"values", rows}};
  spec["mark"] = {{"type", "bar"}, {"tooltip", true}};
  spec["encoding"] = {
      {"x",
       {{"field", "step"},
        {"type", "nominal"},
        {"sort", nullptr},
        {"title", "generation"},
        {"axis", {{"labelAngle", 0}}}}},
      {"xOffset", {{"field", "what"}, {"sort", nullptr}}},
      {"y", {{"field", "count"}, {"type", "quantitative"}, {"axis", {{"tickMinStep", 1}}}}},
      {"color", {{"field", "what"}, {"type", "nominal"}, {"sort", nullptr}, {"title", nullptr}}}};
  return {"generation-counts", "search", "Evaluations per generation",
          "Per generation: new functional hashes trained (generation 0 includes the warm "
          "start), children whose hash was already known (cache hits, never retrained), "
          "children with unusable gradients (invalid), and the evaluations that diverged on "
          "every seed, stopped early or failed after every attempt.",
          spec};
}

ChartSpec TimeChart(const ReportData& data) {
  json rows = json::array();
  for (const GenerationData& g : data.generations) {
    rows.push_back({{"step", StepLabel(data, g)}, {"seconds", g.job_seconds}});
  }
  json spec = ChartBase("Evaluation time per generation", 420, 260);
  spec["data"] = {{"values", rows}};
  spec["mark"] = {{"type", "bar"}, {"color", "#4e79a7"}, {"tooltip", true}};
  spec["encoding"] = {
      {"x",
       {{"field", "step"},
        {"type", "nominal"},
        {"sort", nullptr},
        {"title", "generation"},
        {"axis", {{"labelAngle", 0}}}}},
      {"y", {{"field", "seconds"}, {"type", "quantitative"}, {"title", "job seconds (sum)"}}}};
  return {"generation-time", "search", "Time per generation",
          "Wall-clock seconds of the generation's evaluation jobs, summed over jobs (workers run "
          "them side by side, so the generation took less).",
          spec};
}

}  // namespace

std::vector<ChartSpec> BuildSearchCharts(const ReportData& data) {
  if (data.generations.empty()) return {};
  return {GenerationFrontChart(data), HypervolumeChart(data), CountsChart(data), TimeChart(data)};
}

}  // namespace metapg
