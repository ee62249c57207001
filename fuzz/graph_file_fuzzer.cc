// libFuzzer harness: a graph file (JSON) through the parser and the validator, and a graph
// that loads through the printers, canonical form and the functional hash (which runs the
// interpreter forward and backward). A malformed file must be an InputError (GraphError);
// anything else that escapes, and any sanitizer report, is a finding.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "metapg/core/error.h"
#include "metapg/graph/canonical.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_file.h"
#include "metapg/loss/functional_hash.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  metapg::Graph graph;
  try {
    graph = metapg::GraphFromJson(text, "fuzz.json");
  } catch (const metapg::InputError&) {
    return 0;  // a one-line error is the right answer to a malformed file
  }
  // a graph that loads is valid: everything downstream must take it
  metapg::PrintEquations(graph);
  metapg::GraphFromJson(metapg::GraphToJson(graph), "round trip");
  metapg::Canonicalize(graph);
  metapg::ComputeFunctionalHash(graph);
  return 0;
}
