#pragma once

// A three-objective run's front drawn in its three pairwise projections (f_perf–f_gen,
// f_perf–f_sample, f_gen–f_sample), side by side in one Vega-Lite spec: every meta-validated
// algorithm on its validation scores, the front (Pareto-optimal in all three objectives) in
// red, the warm start as a black square and, with a tune of SAC, its two configurations. A
// point that looks dominated in one projection may be on the front for the third objective.

#include <optional>

#include "metapg/report/report_charts.h"

namespace metapg {

// nullopt for a run whose objectives do not include f_sample, or before meta-validation.
std::optional<ChartSpec> ObjectiveProjectionsChart(const ReportData& data);

}  // namespace metapg
