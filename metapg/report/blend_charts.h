#pragma once

// The report's blended-losses part (paper §4.4, `metapg report DIR --blend BLEND_DIR`): each
// blend curve drawn over the run's validated Pareto set, and a table placing every point
// against the front (on / behind / beyond).

#include <string>
#include <vector>

#include "metapg/report/report_charts.h"
#include "metapg/report/report_data.h"

namespace metapg {

// One chart (section "blends") holding every curve of data.blends; none when there are none
// or the run has not been meta-validated.
std::vector<ChartSpec> BuildBlendCharts(const ReportData& data);

// The HTML below the chart: per curve, what was blended, how it was scored, and its points
// placed against the run's current validated front.
std::string BlendTables(const ReportData& data);

}  // namespace metapg
