#pragma once

// The report's charts as Vega-Lite specs (JSON), each with its data inline, so a spec is
// whole by itself: the report's page hands it to vega-embed, and a user can open it in the
// Vega editor. A chart with no data yet (a run that has not saved a generation) is left out.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metapg/report/report_data.h"

namespace metapg {

struct ChartSpec {
  std::string id;       // unique, an HTML id: "pareto", "hypervolume", "sweep-mass", ...
  std::string section;  // "pareto", "search", "generalization", "training"
  std::string title;
  std::string caption;
  nlohmann::json spec;  // Vega-Lite v5
};

std::vector<ChartSpec> BuildCharts(const ReportData& data);

// The colour of data.algorithms[index] in every chart (the warm start, first, in near-black).
std::string AlgorithmColor(size_t index);

}  // namespace metapg
