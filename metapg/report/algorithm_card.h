#pragma once

// An algorithm's card in the report: its graph drawn (what differs from the warm start
// marked), equations, scores on meta-validation and meta-training, per-seed scores,
// per-configuration returns, the command that retrains it, and files to download.

#include <string>
#include <vector>

#include "metapg/graph/graph.h"
#include "metapg/report/report_data.h"

namespace metapg {

// A file a card offers for download.
struct Download {
  std::string file_name;  // "warm_start_1a2b.json"
  std::string label;      // "graph file (JSON)"
  std::string mime;       // "application/json"
  std::string text;
};

// What an algorithm's card offers: its graph file (first), its DOT drawing, its equations and
// its losses as PyTorch code (metapg/export/pytorch_export.h).
std::vector<Download> CardDownloads(const AlgorithmData& algorithm);

// The command line that retrains the algorithm as the run evaluated it (its graph file saved
// from the card as `graph_file`), with its [genome] training settings, if any.
std::string RetrainCommand(const ReportData& data, const std::string& graph_file,
                           const GenomeValues& settings = {});

// The card of data.algorithms[index] as an HTML <article id="card-HASH" data-card="HASH">.
std::string RenderAlgorithmCard(const ReportData& data, size_t index, const Graph& warm_start);

}  // namespace metapg
