#include "metapg/graph/equation_printer.h"

#include <map>
#include <optional>
#include <sstream>

namespace metapg {
namespace {

struct Printed {
  std::string text;
  Precedence precedence = Precedence::kAtom;
};

bool IsOpenDelimiter(char c) { return c == '(' || c == '[' || c == '|' || c == ',' || c == ';'; }
bool IsCloseDelimiter(char c) { return c == ')' || c == ']' || c == '|' || c == ',' || c == ';'; }

class EquationPrinter {
 public:
  EquationPrinter(const Graph& graph, bool use_names) : graph_(graph) {
    if (use_names) AssignNames();
  }

  Printed Expression(int i) {
    auto named = names_.find(i);
    if (named != names_.end()) return {named->second, Precedence::kAtom};
    return Expand(i);
  }

  // A loss prints in full even when its expression also has a where-clause name.
  std::string Loss(int output) { return Expand(graph_.node(output).inputs[0]).text; }

  std::string Definitions() {
    std::ostringstream out;
    bool first = true;
    for (const auto& [index, name] : names_) {
      out << (first ? "where " : "      ");
      first = false;
      if (graph_.node(index).op == Op::kSample) {
        out << name << " ~ " << Expand(graph_.node(index).inputs[0]).text << "\n";
      } else {
        out << name << " = " << Expand(index).text << "\n";
      }
    }
    return out.str();
  }

 private:
  // the full form of node i, naming its operands where they have names.
  Printed Expand(int i) {
    const Node& node = graph_.node(i);
    const OpInfo& info = Info(node.op);
    if (info.role == OpRole::kInput) return {std::string(info.print), Precedence::kAtom};
    const std::string_view format = info.print;
    std::string text;
    for (size_t pos = 0; pos < format.size();) {
      if (format[pos] != '{') {
        text += format[pos++];
        continue;
      }
      const size_t close = format.find('}', pos);
      const std::string_view token = format.substr(pos + 1, close - pos - 1);
      int operand = node.inputs[token[0] - '0'];
      if (token.size() == 3) operand = graph_.node(operand).inputs[token[2] - '0'];
      Printed inner = Expression(operand);
      if (!IsDelimited(format, pos, close) && NeedsParentheses(inner, info, format, pos)) {
        inner.text = "(" + inner.text + ")";
      }
      text += inner.text;
      pos = close + 1;
    }
    return {text, info.precedence};
  }

  static bool IsDelimited(std::string_view format, size_t open, size_t close) {
    size_t before = open;
    while (before > 0 && format[before - 1] == ' ') --before;
    size_t after = close + 1;
    while (after < format.size() && format[after] == ' ') ++after;
    return before > 0 && IsOpenDelimiter(format[before - 1]) && after < format.size() &&
           IsCloseDelimiter(format[after]);
  }

  static bool NeedsParentheses(const Printed& inner, const OpInfo& info, std::string_view format,
                               size_t open) {
    // the right operand of − and / must bind strictly tighter.
    const std::string_view before = format.substr(0, open);
    const bool strict = before.ends_with("− ") || before.ends_with("/ ");
    const Precedence required = info.operand_precedence;
    return strict ? inner.precedence <= required : inner.precedence < required;
  }

  void AssignNames() {
    std::vector<int> uses(graph_.size(), 0);
    for (const Node& node : graph_.nodes()) {
      for (int from : node.inputs) ++uses[from];
    }
    int next_sample = 1;
    int next_value = 1;
    std::map<std::string, int> sample_names;
    for (int i = graph_.num_inputs(); i < graph_.size() - kNumOutputs; ++i) {
      const Node& node = graph_.node(i);
      if (node.op == Op::kSample) {
        const std::string state = Expand(graph_.node(node.inputs[0]).inputs[1]).text;
        std::string name;
        if (state == "s_t") {
          name = "ã_t";
        } else if (state == "s_t+1") {
          name = "ã_t+1";
        } else {
          name = "ã_" + std::to_string(next_sample++);
        }
        names_[i] = name;
      } else if (uses[i] >= 2 && node.op != Op::kActionDist) {
        if (Expand(i).text.size() > 12) names_[i] = "y" + std::to_string(next_value++);
      }
    }
  }

  const Graph& graph_;
  std::map<int, std::string> names_;
};

}  // namespace

std::string PrintEquations(const Graph& input) {
  const Graph graph = Prune(input);
  EquationPrinter printer(graph, /*use_names=*/true);
  std::ostringstream out;
  out << "L_π = " << printer.Loss(graph.policy_loss_index()) << "\n";
  out << "L_Q = " << printer.Loss(graph.critic_loss_index()) << "\n";
  out << printer.Definitions();
  return out.str();
}

std::string PrintExpression(const Graph& graph, int node) {
  EquationPrinter printer(graph, /*use_names=*/false);
  return printer.Expression(node).text;
}

}  // namespace metapg
