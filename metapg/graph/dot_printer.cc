#include "metapg/graph/dot_printer.h"

#include <sstream>

namespace metapg {
namespace {

std::string Escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string PrintDot(const Graph& graph, const DotOptions& options) {
  const std::vector<bool> live = ReachesOutput(graph);
  std::ostringstream out;
  out << "digraph loss {\n  rankdir=TB;\n  node [fontname=\"Helvetica\"];\n";
  for (int i = 0; i < graph.size(); ++i) {
    if (!live[i] && !options.include_dead_nodes) continue;
    const OpInfo& info = Info(graph.node(i).op);
    const char* shape = info.role == OpRole::kInput    ? "box"
                        : info.role == OpRole::kOutput ? "doubleoctagon"
                                                       : "ellipse";
    const std::string label =
        info.role == OpRole::kOperation ? std::string(info.name) : std::string(info.print);
    out << "  n" << i << " [label=\"" << Escape(label) << "\", shape=" << shape;
    if (!live[i]) out << ", color=gray, fontcolor=gray";
    if (static_cast<size_t>(i) < options.highlighted.size() && options.highlighted[i]) {
      out << ", style=filled, fillcolor=\"#ffc966\"";
    }
    out << "];\n";
  }
  for (int i = 0; i < graph.size(); ++i) {
    if (!live[i] && !options.include_dead_nodes) continue;
    const Node& node = graph.node(i);
    const bool label_slots = node.inputs.size() > 1 && !Info(node.op).commutative;
    for (size_t slot = 0; slot < node.inputs.size(); ++slot) {
      out << "  n" << node.inputs[slot] << " -> n" << i;
      if (label_slots) out << " [label=\"" << slot << "\"]";
      if (!live[i]) out << " [color=gray]";
      out << ";\n";
    }
  }
  out << "}\n";
  return out.str();
}

}  // namespace metapg
