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

}  // namespace metapg
