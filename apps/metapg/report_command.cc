// metapg report: the HTML report of a finished or running experiment (docs/REPORT.md).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/report/html_report.h"
#include "metapg/search/failed_evaluations.h"
#include "metapg/store/experiment_store.h"

namespace metapg::cli {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::string dir;
  std::string out;
  std::string tune;                 // a tune of SAC to compare with
  std::vector<std::string> blends;  // `metapg blend` output directories to draw
};

void Report(const ReportArgs& args) {
  const bool url = ExperimentStore::IsPostgresLocation(args.dir);
  if (url && args.out.empty()) {
    throw InputError(args.dir + ": a store URI has no directory to write into; give --out FILE");
  }
  const fs::path store_path = url ? fs::path(args.dir) : fs::path(args.dir) / "experiment.db";
  if (!url && !fs::exists(store_path)) {
    throw InputError(store_path.string() + ": no experiment here");
  }
  const WebAssets assets = LoadWebAssets(WebDir());  // before reading: a missing bundle fails fast
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(store_path.string());
  const std::string out = args.out.empty() ? DefaultReportPath(args.dir) : args.out;
  const FailureTally failures = WriteHtmlReport(*store, out, assets, args.tune, args.blends);
  std::printf("wrote %s\n", out.c_str());
  ThrowIfFailed(failures, "report " + out);  // written; its failed cells: exit 4, one line
}

}  // namespace

std::string DefaultReportPath(const std::string& dir) {
  return (fs::path(dir) / "report.html").string();
}

void AddReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* report = app.add_subcommand(
      "report", "write a self-contained HTML report of an experiment (opens offline)");
  report
      ->add_option("dir", args->dir,
                   "the experiment's output directory, or its store's postgresql:// URI")
      ->required();
  report->add_option("--out", args->out, "the HTML file (default DIR/report.html)");
  report->add_option("--tune", args->tune,
                     "a finished `metapg tune` of SAC: its best-performance and "
                     "best-generalizability configurations beside the Pareto set");
  report->add_option("--blend", args->blends,
                     "a `metapg blend --out` directory (repeatable): its curve drawn over the "
                     "Pareto set, each point placed against the front");
  report->callback([args] { Report(*args); });
}

}  // namespace metapg::cli
