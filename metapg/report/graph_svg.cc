#include "metapg/report/graph_svg.h"

#include <graphviz/gvc.h>

#include <memory>
#include <unordered_set>

#include "metapg/core/error.h"
#include "metapg/graph/canonical.h"
#include "metapg/graph/dot_printer.h"
#include "metapg/graph/op.h"

namespace metapg {
namespace {

struct ContextDeleter {
  void operator()(GVC_t* context) const { gvFreeContext(context); }
};
struct GraphDeleter {
  void operator()(Agraph_t* graph) const { agclose(graph); }
};

// Frees the layout before the graph (Graphviz's order).
class Layout {
 public:
  Layout(GVC_t* context, Agraph_t* graph) : context_(context), graph_(graph) {
    ok_ = gvLayout(context, graph, "dot") == 0;
  }
  ~Layout() {
    if (ok_) gvFreeLayout(context_, graph_);
  }
  Layout(const Layout&) = delete;
  Layout& operator=(const Layout&) = delete;
  bool ok() const { return ok_; }

 private:
  GVC_t* context_;
  Agraph_t* graph_;
  bool ok_ = false;
};

}  // namespace

std::vector<bool> NodesNotIn(const Graph& graph, const Graph& reference) {
  const std::vector<uint64_t> reference_hashes = StructuralHashes(reference);
  const std::unordered_set<uint64_t> known(reference_hashes.begin(), reference_hashes.end());
  const std::vector<uint64_t> hashes = StructuralHashes(graph);
  std::vector<bool> out(graph.size(), false);
  for (int i = 0; i < graph.size(); ++i) {
    out[i] = Info(graph.node(i).op).role == OpRole::kOperation && !known.count(hashes[i]);
  }
  return out;
}

std::string RenderDotSvg(const std::string& dot) {
  const std::unique_ptr<GVC_t, ContextDeleter> context(gvContext());
  if (!context) throw InternalError("graphviz: no context");
  const std::unique_ptr<Agraph_t, GraphDeleter> graph(agmemread(dot.c_str()));
  if (!graph) throw InternalError("graphviz: cannot read the DOT text:\n" + dot);
  const Layout layout(context.get(), graph.get());
  if (!layout.ok()) throw InternalError("graphviz: the dot layout failed");
  char* data = nullptr;
  unsigned int length = 0;
  if (gvRenderData(context.get(), graph.get(), "svg", &data, &length) != 0 || data == nullptr) {
    throw InternalError("graphviz: SVG rendering failed (is the core plugin installed?)");
  }
  std::string svg(data, length);
  gvFreeRenderData(data);
  const size_t start = svg.find("<svg");
  if (start == std::string::npos) throw InternalError("graphviz: the output holds no <svg>");
  return svg.substr(start);
}

std::string DrawGraphSvg(const Graph& graph, const Graph& reference) {
  DotOptions options;
  options.highlighted = NodesNotIn(graph, reference);
  return RenderDotSvg(PrintDot(graph, options));
}

}  // namespace metapg
