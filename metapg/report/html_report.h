#pragma once

// The report as one self-contained HTML file: the data and the Vega-Lite specs as JSON, the
// Vega, Vega-Lite and vega-embed bundles and the page's own script and style inlined, the
// graph drawings as inline SVG. It opens from disk with no server and no network.

#include <string>
#include <vector>

#include "metapg/report/algorithm_card.h"
#include "metapg/report/report_charts.h"
#include "metapg/report/report_data.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/store/experiment_store.h"

namespace metapg {

// The scripts and the style the page inlines, read from the web folder.
struct WebAssets {
  std::string vega, vega_lite, vega_embed;  // node_modules/*/build/*.min.js (npm ci)
  std::string script, style;                // report.js, report.css
};

// The web folder: $METAPG_REPORT_WEB_DIR, else the source tree's metapg/report/web (compiled
// in). The report cannot be written without it.
std::string WebDir();

// Reads the assets from `dir`; a missing file is an InputError naming it and saying how to
// install it (scripts/install-deps runs `npm ci` there).
WebAssets LoadWebAssets(const std::string& dir);

std::string RenderHtmlReport(const ReportData& data, const std::vector<ChartSpec>& charts,
                             const WebAssets& assets);

// Reads the store (and, when `tuned_sac_dir` is given, that tune of SAC to compare with, and
// each of `blend_dirs`, `metapg blend` curves to draw over the Pareto set),
// renders and writes `out_path` atomically (a temporary file beside it, then a rename): a
// reader never sees half a report. Returns the failed evaluations its comparison table marks
// (`metapg report` then exits 4, as `metapg show DIR --tables` does).
FailureTally WriteHtmlReport(ExperimentStore& store, const std::string& out_path,
                             const WebAssets& assets, const std::string& tuned_sac_dir = "",
                             const std::vector<std::string>& blend_dirs = {});

}  // namespace metapg
