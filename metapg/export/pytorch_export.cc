#include "metapg/export/pytorch_export.h"

#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "metapg/core/check.h"
#include "metapg/core/error.h"
#include "metapg/export/pytorch_prelude.h"
#include "metapg/graph/canonical.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_inputs.h"

namespace metapg {
namespace {

namespace text = pytorch_text;

// The Python name of an input node, as the loss functions' parameters call it.
std::string_view InputName(Op op) {
  switch (op) {
    case Op::kPolicy:
      return "policy";
    case Op::kQ1:
      return "q1";
    case Op::kQ2:
      return "q2";
    case Op::kQTarget1:
      return "q1_target";
    case Op::kQTarget2:
      return "q2_target";
    case Op::kState:
      return "s_t";
    case Op::kNextState:
      return "s_tp1";
    case Op::kAction:
      return "a_t";
    case Op::kReward:
      return "r_t";
    case Op::kDiscount:
      return "gamma";
    case Op::kDone:
      return "done_t";
    default:
      break;
  }
  METAPG_CHECK(false) << "not an input: " << Info(op).name;
  return "";
}

// Replaces {0}, {1}, ... in `format` by `args`.
std::string Format(std::string_view format, const std::vector<std::string>& args) {
  std::string out;
  for (size_t i = 0; i < format.size(); ++i) {
    if (format[i] == '{' && i + 2 < format.size() && format[i + 2] == '}') {
      out += args[format[i + 1] - '0'];
      i += 2;
    } else {
      out += format[i];
    }
  }
  return out;
}

// The Python expression of each op over its operands' names; helpers are in the prelude.
std::string_view PythonForm(Op op) {
  switch (op) {
    case Op::kAdd2:
      return "{0} + {1}";
    case Op::kAdd3:
      return "{0} + {1} + {2}";
    case Op::kAdd4:
      return "{0} + {1} + {2} + {3}";
    case Op::kMul2:
      return "{0} * {1}";
    case Op::kMul3:
      return "{0} * {1} * {2}";
    case Op::kSub:
      return "{0} - {1}";
    case Op::kDiv:
      return "_div({0}, {1})";
    case Op::kActionDist:
      return "_action_dist({0}, {1})";
    case Op::kQValue:
      return "_q_value({0}, {1}, {2})";
    case Op::kStopGradient:
      return "{0}.detach()";
    case Op::kSample:
      return "_sample({0}, eps({1}, {0}))";  // {1}: the sample's number
    case Op::kLogProb:
      return "_log_prob({0}, {1})";
    case Op::kMeanLast:
      return "{0}.mean(-1)";
    case Op::kSumLast:
      return "{0}.sum(-1)";
    case Op::kStdLast:
      return "_std({0})";
    case Op::kMeanAll:
      return "{0}.mean()";
    case Op::kSumAll:
      return "{0}.sum()";
    case Op::kStdAll:
      return "_std({0}.reshape(-1))";
    case Op::kCumsum:
      return "torch.cumsum({0}, -1)";
    case Op::kDiscountedCumsum:
      return "_discounted_cumsum({0}, {1})";
    case Op::kSquaredDiff:
      return "torch.square({0} - {1})";
    case Op::kNeg:
      return "-{0}";
    case Op::kScale0p1:
      return "0.1 * {0}";
    case Op::kScale0p01:
      return "0.01 * {0}";
    case Op::kScale0p5:
      return "0.5 * {0}";
    case Op::kScale2:
      return "2.0 * {0}";
    case Op::kMinLast:
      return "_min_last({0})";
    case Op::kMaxLast:
      return "_max_last({0})";
    case Op::kMin2:
      return "_min2({0}, {1})";
    case Op::kMax2:
      return "_max2({0}, {1})";
    case Op::kClamp:
      return "_clamp({0})";
    case Op::kAbs:
      return "torch.abs({0})";
    case Op::kSquare:
      return "torch.square({0})";
    case Op::kLog:
      return "_log({0})";
    case Op::kExp:
      return "torch.exp({0})";
    case Op::kSin:
      return "torch.sin({0})";
    case Op::kCos:
      return "torch.cos({0})";
    case Op::kTan:
      return "torch.tan({0})";
    case Op::kAtan:
      return "torch.atan({0})";
    case Op::kTanh:
      return "torch.tanh({0})";
    case Op::kQValues:
      return "_q_values({0}, {1})";
    case Op::kLogProbs:
      return "{0}";  // a categorical distribution is log π(·|s) already
    case Op::kProbs:
      return "torch.exp({0})";
    default:
      break;
  }
  METAPG_CHECK(false) << "no Python form for " << Info(op).name;
  return "";
}

// The helper text an op needs in a graph for `space`, or empty. The ops whose numbers follow
// the space keep one Python form and get the space's helper: the one place the export is
// adapted to the action space, as Kernel(op, space) is for the interpreter.
std::string_view HelperOf(Op op, ActionSpace space) {
  if (space == ActionSpace::kDiscrete) {
    switch (op) {
      case Op::kActionDist:
        return text::kCategoricalActionDist;
      case Op::kQValue:
        return text::kCategoricalQValue;
      case Op::kQValues:
        return text::kCategoricalQValues;
      case Op::kSample:
        return text::kCategoricalSample;
      case Op::kLogProb:
        return text::kCategoricalLogProb;
      default:
        break;
    }
  }
  switch (op) {
    case Op::kDiv:
      return text::kDiv;
    case Op::kActionDist:
      return text::kActionDist;
    case Op::kQValue:
      return text::kQValue;
    case Op::kSample:
      return text::kSample;
    case Op::kLogProb:
      return text::kLogProb;
    case Op::kStdLast:
    case Op::kStdAll:
      return text::kStd;
    case Op::kMinLast:
    case Op::kMaxLast:
      return text::kMinMaxLast;
    case Op::kMin2:
    case Op::kMax2:
      return text::kMinMax2;
    case Op::kClamp:
      return text::kClamp;
    case Op::kLog:
      return text::kLog;
    case Op::kDiscountedCumsum:
      return text::kDiscountedCumsum;
    default:
      return {};
  }
}

// `text` with every `marker` replaced by `by`.
std::string ReplaceAll(std::string text, std::string_view marker, std::string_view by) {
  for (size_t at = text.find(marker); at != std::string::npos; at = text.find(marker, at)) {
    text.replace(at, marker.size(), by);
    at += by.size();
  }
  return text;
}

// A node's expression longer than this is not repeated as its line's comment.
constexpr size_t kMaxCommentBytes = 72;

class Exporter {
 public:
  explicit Exporter(const Graph& graph)
      : graph_(Canonicalize(graph)), types_(Validate(graph_)), space_(graph_.action_space()) {
    int samples = 0;
    sample_number_.assign(graph_.size(), -1);
    for (int i = 0; i < graph_.size(); ++i) {
      if (graph_.node(i).op == Op::kSample) sample_number_[i] = samples++;
    }
    num_samples_ = samples;
  }

  std::string Module(const PytorchExportOptions& options) {
    std::ostringstream out;
    const std::string policy = LossFunction("_policy_loss", graph_.policy_loss_index(), "L_π");
    const std::string critic = LossFunction("_critic_loss", graph_.critic_loss_index(), "L_Q");
    out << "r\"\"\"L_π and L_Q of a metapg loss graph, exported by `metapg graph export`.\n\n"
        << "Source: " << options.source << "\n\n";
    std::istringstream equations(PrintEquations(graph_));
    for (std::string line; std::getline(equations, line);) out << "    " << line << "\n";
    const bool discrete = space_ == ActionSpace::kDiscrete;
    out << "\nCall losses(...) from a " << (discrete ? "DQN- or discrete-SAC-style" : "SAC-style")
        << " training loop: docs/EXPORT.md, and losses'\n"
           "docstring for the interfaces of the networks and the batch. Every op is written in\n"
           "the numerically safe form metapg's interpreter computes (metapg/graph/op.cc).\n"
           "\"\"\"\n";
    out << text::kImports;
    out << "NUM_SAMPLES = " << num_samples_
        << (discrete ? "  # sampled actions; noise[k] is the epsilon of sample k\n"
                     : "  # reparameterized samples; noise[k] is the epsilon of sample k\n");
    // the canonical graph holds done_t only when a loss reads it
    const bool dones = graph_.inputs().done;
    std::string entry(text::kEntryPoint);
    entry = ReplaceAll(entry, "{networks_doc}",
                       discrete ? text::kDiscreteNetworksDoc : text::kContinuousNetworksDoc);
    entry = ReplaceAll(entry, "{actions_doc}", discrete ? text::kDiscreteActionsDoc : "");
    entry = ReplaceAll(entry, "{noise_doc}",
                       discrete ? text::kDiscreteNoiseDoc : text::kContinuousNoiseDoc);
    entry = ReplaceAll(entry, "{actions_field}", discrete ? text::kDiscreteActionsField : "");
    entry = ReplaceAll(entry, "{dones_doc}", dones ? text::kDonesDoc : "");
    entry = ReplaceAll(entry, "{dones_field}", dones ? text::kDonesField : "");
    entry = ReplaceAll(entry, "{dones_arg}", dones ? text::kDonesArg : "");
    out << entry << "\n" << policy << "\n" << critic;
    out << ReplaceAll(std::string(text::kPlumbing), "{noise_like}",
                      discrete ? text::kDiscreteNoiseLike : text::kContinuousNoiseLike);
    if (discrete) out << text::kActionIndices;
    if (dones) out << text::kBatchDones;
    out << "\n\n# ---- ops (metapg/graph/op.cc) " << std::string(60, '-') << "\n";
    std::set<std::string_view> emitted;
    for (int i = graph_.num_inputs(); i < graph_.size(); ++i) {
      const std::string_view helper = HelperOf(graph_.node(i).op, space_);
      if (!helper.empty() && emitted.insert(helper).second) out << helper;
    }
    return out.str();
  }

 private:
  std::string Name(int node) const {
    const Op op = graph_.node(node).op;
    if (Info(op).role == OpRole::kInput) return std::string(InputName(op));
    return "x" + std::to_string(node);
  }

  // Operand `slot` of node i as Python reads it; a [batch] operand of a [batch, x] result
  // becomes a column so that it broadcasts along the trailing axis, as the kernels do.
  std::string Operand(int i, int slot) const {
    const int from = graph_.node(i).inputs[slot];
    std::string name = Name(from);
    if (Info(graph_.node(i).op).rule == TypeRule::kElementwise &&
        types_[from].shape == Shape::kBatch &&
        (types_[i].shape == Shape::kBatchAction || types_[i].shape == Shape::kBatchState ||
         types_[i].shape == Shape::kBatchActions)) {
      name += ".unsqueeze(-1)";
    }
    return name;
  }

  std::string Line(int i) const {
    const Node& node = graph_.node(i);
    std::vector<std::string> args;
    for (size_t slot = 0; slot < node.inputs.size(); ++slot) {
      args.push_back(Operand(i, static_cast<int>(slot)));
    }
    if (node.op == Op::kSample) args.push_back(std::to_string(sample_number_[i]));
    std::string line = "    " + Name(i) + " = " + Format(PythonForm(node.op), args);
    const std::string expression = PrintExpression(graph_, i);
    if (expression.size() <= kMaxCommentBytes) line += "  # " + expression;
    return line + "\n";
  }

  // The function computing one loss: every operation node it reads, in graph order.
  std::string LossFunction(std::string_view name, int output, std::string_view symbol) const {
    std::vector<bool> reads(graph_.size(), false);
    reads[output] = true;
    for (int i = output; i >= graph_.num_inputs(); --i) {
      if (!reads[i]) continue;
      for (int from : graph_.node(i).inputs) reads[from] = true;
    }
    std::ostringstream out;
    out << "\ndef " << name
        << "(policy, q1, q2, q1_target, q2_target, s_t, s_tp1, a_t, r_t, gamma, eps"
        << (graph_.inputs().done ? text::kDonesArg : "") << "):\n"
        << "    \"\"\"" << symbol << " (the module's docstring prints it).\"\"\"\n";
    for (int i = graph_.num_inputs(); i < output; ++i) {
      if (reads[i] && Info(graph_.node(i).op).role == OpRole::kOperation) out << Line(i);
    }
    out << "    return " << Name(graph_.node(output).inputs[0]) << "\n";
    return out.str();
  }

  Graph graph_;
  std::vector<ValueType> types_;
  ActionSpace space_;
  std::vector<int> sample_number_;
  int num_samples_ = 0;
};

}  // namespace

bool CanExportPytorch(const Graph& graph) { return !graph.inputs().on_policy; }

std::string ExportPytorch(const Graph& graph, const PytorchExportOptions& options) {
  Validate(graph);  // a GraphError names the node before the canonical form is taken
  if (!CanExportPytorch(graph)) {
    // the module's interface is the replay trainer's (a batch of transitions, the critics)
    std::string inputs;
    for (Op op : OnPolicyInputOps())
      inputs += (inputs.empty() ? "" : ", ") + std::string(Info(op).name);
    throw InputError(options.source + ": exporting a graph for the on-policy trainer (inputs " +
                     inputs +
                     ") is not supported; metapg graph export writes graphs for the off-policy "
                     "trainer");
  }
  return Exporter(graph).Module(options);
}

}  // namespace metapg
