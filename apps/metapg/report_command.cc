// metapg report: the HTML report of a finished or running experiment (docs/REPORT.md).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/report/html_report.h"
#include "metapg/store/experiment_store.h"

namespace metapg::cli {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::string dir;
  std::string out;
};

void Report(const ReportArgs& args) {
  const fs::path store_path = fs::path(args.dir) / "experiment.db";
  if (!fs::exists(store_path)) throw InputError(store_path.string() + ": no experiment here");
  const WebAssets assets = LoadWebAssets(WebDir());  // before reading: a missing bundle fails fast
  std::unique_ptr<ExperimentStore> store = ExperimentStore::Open(store_path.string());
  const std::string out = args.out.empty() ? DefaultReportPath(args.dir) : args.out;
  WriteHtmlReport(*store, out, assets);
  std::printf("wrote %s\n", out.c_str());
}

}  // namespace

std::string DefaultReportPath(const std::string& dir) {
  return (fs::path(dir) / "report.html").string();
}

void AddReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* report = app.add_subcommand(
      "report", "write a self-contained HTML report of an experiment (opens offline)");
  report->add_option("dir", args->dir, "the experiment's output directory")->required();
  report->add_option("--out", args->out, "the HTML file (default DIR/report.html)");
  report->callback([args] { Report(*args); });
}

}  // namespace metapg::cli
