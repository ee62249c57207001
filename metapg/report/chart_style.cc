#include "metapg/report/chart_style.h"

namespace metapg {
namespace {

using nlohmann::json;

constexpr const char* kSchema = "https://vega.github.io/schema/vega-lite/v5.json";

}  // namespace

nlohmann::json ChartBase(const std::string& title, int width, int height) {
  return {{"$schema", kSchema},
          {"title", title},
          {"width", width},
          {"height", height},
          {"config",
           {{"font", "Helvetica, Arial, sans-serif"},
            {"axis", {{"labelFontSize", 12}, {"titleFontSize", 13}}},
            {"legend", {{"labelFontSize", 12}, {"titleFontSize", 12}, {"labelLimit", 260}}},
            {"title", {{"fontSize", 15}}}}}};
}

nlohmann::json FitnessAxis(const std::string& field, const std::string& title) {
  return {
      {"field", field}, {"type", "quantitative"}, {"title", title}, {"scale", {{"zero", false}}}};
}

nlohmann::json PerfAxis() {
  return FitnessAxis("f_perf", "f_perf (stability-adjusted performance)");
}

nlohmann::json GenAxis() {
  return FitnessAxis("f_gen", "f_gen (stability-adjusted generalizability)");
}

nlohmann::json KindScale(const nlohmann::json& domain, const nlohmann::json& range) {
  return {{"field", "kind"},
          {"type", "nominal"},
          {"title", nullptr},
          {"scale", {{"domain", domain}, {"range", range}}}};
}

}  // namespace metapg
