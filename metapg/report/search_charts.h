#pragma once

// The report's charts of the search over generations: each generation's parents and first
// front on training fitness, the hypervolume of that front, the children and evaluations per
// generation, and the time the generation's jobs took.

#include <vector>

#include "metapg/report/report_charts.h"
#include "metapg/report/report_data.h"

namespace metapg {

// Empty when no generation is saved yet.
std::vector<ChartSpec> BuildSearchCharts(const ReportData& data);

}  // namespace metapg
