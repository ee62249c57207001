#include "metapg/graph/op.h"

#include <array>
#include <unordered_map>

#include "metapg/core/check.h"

namespace metapg {
namespace {

using P = Precedence;
using R = TypeRule;
constexpr bool kCommutes = true;
constexpr bool kOrdered = false;

OpInfo Input(Op op, std::string_view name, std::string_view print, ValueType type,
             std::string_view doc) {
  return {op, name, OpRole::kInput, 0, R::kInput, kOrdered, print, P::kAtom, P::kAtom, doc, type};
}

OpInfo Operation(Op op, std::string_view name, int arity, TypeRule rule, bool commutative,
                 std::string_view print, Precedence precedence, std::string_view doc) {
  return {op,          name,  OpRole::kOperation, arity,      rule,
          commutative, print, precedence,         precedence, doc};
}

OpInfo Output(Op op, std::string_view name, std::string_view print, std::string_view doc) {
  return {op, name, OpRole::kOutput, 1, R::kLoss, kOrdered, print, P::kAtom, P::kAtom, doc};
}

// The catalogue, in Op order (checked at first use).
std::vector<OpInfo> BuildTable() {
  const ValueType batch = ValueType::Tensor(Shape::kBatch);
  const ValueType state = ValueType::Tensor(Shape::kBatchState);
  const ValueType action = ValueType::Tensor(Shape::kBatchAction);
  return {
      Input(Op::kPolicy, "pi", "π", ValueType::PolicyNetwork(), "the policy network"),
      Input(Op::kQ1, "q1", "Q1", ValueType::CriticNetwork(), "critic 1 (trained by L_Q)"),
      Input(Op::kQ2, "q2", "Q2", ValueType::CriticNetwork(), "critic 2 (trained by L_Q)"),
      Input(Op::kQTarget1, "qtarg1", "Qtarg1", ValueType::CriticNetwork(),
            "target critic 1 (Polyak-averaged, never trained by a loss)"),
      Input(Op::kQTarget2, "qtarg2", "Qtarg2", ValueType::CriticNetwork(),
            "target critic 2 (Polyak-averaged, never trained by a loss)"),
      Input(Op::kState, "s_t", "s_t", state, "batch of states"),
      Input(Op::kNextState, "s_tp1", "s_t+1", state, "batch of next states"),
      Input(Op::kAction, "a_t", "a_t", action, "batch of actions taken"),
      Input(Op::kReward, "r_t", "r_t", batch, "batch of rewards, times the reward scale"),
      Input(Op::kDiscount, "gamma", "γ", ValueType::Tensor(Shape::kScalar), "discount factor"),

      Operation(Op::kAdd2, "add2", 2, R::kElementwise, kCommutes, "{0} + {1}", P::kAdditive,
                "x + y, broadcasting"),
      Operation(Op::kAdd3, "add3", 3, R::kElementwise, kCommutes, "{0} + {1} + {2}", P::kAdditive,
                "x + y + z, broadcasting; summed in double, rounded once"),
      Operation(Op::kAdd4, "add4", 4, R::kElementwise, kCommutes, "{0} + {1} + {2} + {3}",
                P::kAdditive, "w + x + y + z, broadcasting; summed in double, rounded once"),
      Operation(Op::kMul2, "mul2", 2, R::kElementwise, kCommutes, "{0}·{1}", P::kMultiplicative,
                "x·y element-wise, broadcasting"),
      Operation(Op::kMul3, "mul3", 3, R::kElementwise, kCommutes, "{0}·{1}·{2}", P::kMultiplicative,
                "x·y·z element-wise; multiplied in double, rounded once"),
      Operation(Op::kSub, "sub", 2, R::kElementwise, kOrdered, "{0} − {1}", P::kAdditive,
                "x − y, broadcasting"),
      Operation(Op::kDiv, "div", 2, R::kElementwise, kOrdered, "{0} / {1}", P::kMultiplicative,
                "x / (y + copysign(1e-6, y)): the denominator's magnitude is at least 1e-6"),
      Operation(Op::kActionDist, "action_dist", 2, R::kActionDist, kOrdered, "{0}(·|{1})", P::kAtom,
                "the policy applied to a state: a tanh-squashed Gaussian (discrete actions: a "
                "categorical distribution over the policy's logits)"),
      Operation(Op::kQValue, "q_value", 3, R::kQValue, kOrdered, "{0}({1}, {2})", P::kAtom,
                "a critic applied to (state, action) (discrete actions: its value for the "
                "action taken)"),
      Operation(Op::kStopGradient, "stop_gradient", 1, R::kUnary, kOrdered, "sg({0})", P::kAtom,
                "identity forward; no gradient flows back through it"),
      Operation(Op::kSample, "sample", 1, R::kSample, kOrdered, "ã({0})", P::kAtom,
                "reparameterized sample tanh(loc + scale·ε), ε ~ N(0, 1) (discrete actions: "
                "the action index at the uniform Φ(ε), no gradient)"),
      Operation(Op::kLogProb, "log_prob", 2, R::kLogProb, kOrdered, "log {0.0}({1}|{0.1})",
                P::kUnary,
                "log-density of an action, summed over action dims (ACME: ±0.999 clip, "
                "tail masses beyond it) (discrete actions: log π(a|s) of the action given)"),
      Operation(Op::kMeanLast, "mean_last", 1, R::kReduceLast, kOrdered, "mean_last({0})", P::kAtom,
                "mean over the last axis"),
      Operation(Op::kSumLast, "sum_last", 1, R::kReduceLast, kOrdered, "sum_last({0})", P::kAtom,
                "sum over the last axis"),
      Operation(Op::kStdLast, "std_last", 1, R::kReduceLast, kOrdered, "std_last({0})", P::kAtom,
                "population std over the last axis, sqrt(var + 1e-8)"),
      Operation(Op::kMeanAll, "mean_all", 1, R::kReduceAll, kOrdered, "E[{0}]", P::kAtom,
                "mean over the whole array"),
      Operation(Op::kSumAll, "sum_all", 1, R::kReduceAll, kOrdered, "Σ[{0}]", P::kAtom,
                "sum over the whole array"),
      Operation(Op::kStdAll, "std_all", 1, R::kReduceAll, kOrdered, "std[{0}]", P::kAtom,
                "population std over the whole array, sqrt(var + 1e-8)"),
      Operation(Op::kCumsum, "cumsum", 1, R::kScanLast, kOrdered, "cumsum({0})", P::kAtom,
                "cumulative sum along the last axis"),
      Operation(Op::kDiscountedCumsum, "discounted_cumsum", 2, R::kDiscountedScan, kOrdered,
                "dcumsum({0}; {1})", P::kAtom,
                "reverse discounted sum along the last axis: y_i = x_i + d·y_(i+1)"),
      Operation(Op::kSquaredDiff, "squared_diff", 2, R::kElementwise, kCommutes, "({0} − {1})²",
                P::kAtom, "(x − y)², broadcasting"),
      Operation(Op::kNeg, "neg", 1, R::kUnary, kOrdered, "−{0}", P::kUnary, "−x"),
      Operation(Op::kScale0p1, "scale_0.1", 1, R::kUnary, kOrdered, "0.1·{0}", P::kMultiplicative,
                "0.1·x"),
      Operation(Op::kScale0p01, "scale_0.01", 1, R::kUnary, kOrdered, "0.01·{0}",
                P::kMultiplicative, "0.01·x"),
      Operation(Op::kScale0p5, "scale_0.5", 1, R::kUnary, kOrdered, "0.5·{0}", P::kMultiplicative,
                "0.5·x"),
      Operation(Op::kScale2, "scale_2", 1, R::kUnary, kOrdered, "2·{0}", P::kMultiplicative, "2·x"),
      Operation(Op::kMinLast, "min_last", 1, R::kReduceLast, kOrdered, "min_last({0})", P::kAtom,
                "minimum over the last axis (gradient to the first minimum)"),
      Operation(Op::kMaxLast, "max_last", 1, R::kReduceLast, kOrdered, "max_last({0})", P::kAtom,
                "maximum over the last axis (gradient to the first maximum)"),
      Operation(Op::kMin2, "min", 2, R::kElementwise, kCommutes, "min({0}, {1})", P::kAtom,
                "element-wise minimum (ties send the gradient to both halves equally)"),
      Operation(Op::kMax2, "max", 2, R::kElementwise, kCommutes, "max({0}, {1})", P::kAtom,
                "element-wise maximum (ties send the gradient to both halves equally)"),
      Operation(Op::kClamp, "clamp", 1, R::kUnary, kOrdered, "clip({0}, −1, 1)", P::kAtom,
                "clamp to [−1, 1]; gradient 1 strictly inside, 0 outside"),
      Operation(Op::kAbs, "abs", 1, R::kUnary, kOrdered, "|{0}|", P::kAtom,
                "|x|; gradient sign(x), 0 at 0"),
      Operation(Op::kSquare, "square", 1, R::kUnary, kOrdered, "{0}²", P::kAtom, "x²"),
      Operation(Op::kLog, "log", 1, R::kUnary, kOrdered, "log({0})", P::kAtom,
                "log(|x| + 1e-8): finite for every finite x"),
      Operation(Op::kExp, "exp", 1, R::kUnary, kOrdered, "exp({0})", P::kAtom,
                "exp(x), not clamped: an overflow is a divergence, scored as such"),
      Operation(Op::kSin, "sin", 1, R::kUnary, kOrdered, "sin({0})", P::kAtom, "sin(x)"),
      Operation(Op::kCos, "cos", 1, R::kUnary, kOrdered, "cos({0})", P::kAtom, "cos(x)"),
      Operation(Op::kTan, "tan", 1, R::kUnary, kOrdered, "tan({0})", P::kAtom,
                "tan(x) (finite in float away from the poles)"),
      Operation(Op::kAtan, "atan", 1, R::kUnary, kOrdered, "atan({0})", P::kAtom, "atan(x)"),
      Operation(Op::kTanh, "tanh", 1, R::kUnary, kOrdered, "tanh({0})", P::kAtom, "tanh(x)"),

      Output(Op::kPolicyLoss, "policy_loss", "L_π", "trains the policy parameters only"),
      Output(Op::kCriticLoss, "critic_loss", "L_Q", "trains the parameters of Q1 and Q2 only"),

      Input(Op::kDone, "done_t", "d_t", batch,
            "batch of terminal flags: 1 where s_t+1 is terminal, 0 otherwise (a time limit is "
            "never terminal); only on tasks that can terminate"),

      Operation(Op::kQValues, "q_values", 2, R::kQValues, kOrdered, "{0}({1}, ·)", P::kAtom,
                "discrete actions: a critic applied to a state, one value per action"),
      Operation(Op::kLogProbs, "log_probs", 1, R::kPerAction, kOrdered, "log {0.0}(·|{0.1})",
                P::kUnary,
                "discrete actions: log π(a|s) for every action a, the stable log-softmax of "
                "the policy's logits"),
      Operation(Op::kProbs, "probs", 1, R::kPerAction, kOrdered, "{0.0}(·|{0.1})", P::kAtom,
                "discrete actions: π(a|s) for every action a, the softmax of the policy's "
                "logits; Σ_a π(a|s)·f(a) is sum_last(probs·f)"),

      Input(Op::kValueNet, "v", "V", ValueType::ValueNetwork(),
            "on-policy: the state-value network (trained by L_Q with the critics)"),
      Input(Op::kLogProbOld, "logp_old_t", "logπ_old", batch,
            "on-policy: log π_old(a_t|s_t), the behaviour policy's log-probability of a_t, "
            "recorded at rollout"),
      Input(Op::kValueOld, "v_old_t", "V_old", batch,
            "on-policy: V_old(s_t), the value network's output recorded at rollout"),
      Input(Op::kAdvantage, "adv_t", "Â_t", batch,
            "on-policy: the trainer's GAE(γ, λ) advantage of (s_t, a_t), unnormalized; a "
            "truncation bootstraps from V_old(s_t+1), a termination does not"),
      Input(Op::kReturn, "ret_t", "R_t", batch,
            "on-policy: the trainer's return target Â_t + V_old(s_t)"),
      Input(Op::kClipEpsilon, "eps", "ε", ValueType::Tensor(Shape::kScalar),
            "on-policy: the clip coefficient ε (rollout.clip_coef)"),
      Operation(Op::kStateValue, "state_value", 2, R::kStateValue, kOrdered, "{0}({1})", P::kAtom,
                "on-policy: the state-value network applied to a state, [batch]"),
      Operation(Op::kClipRatio, "clip_ratio", 2, R::kClipScalar, kOrdered, "clip({0}, 1 ± {1})",
                P::kAtom,
                "on-policy: clamp to [1 − e, 1 + e] (PPO's ratio clip); gradient 1 strictly "
                "inside, 0 outside (to e: −1 below, +1 above)"),
      Operation(Op::kClipEpsilonRange, "clip_eps", 2, R::kClipScalar, kOrdered, "clip({0}, ±{1})",
                P::kAtom,
                "on-policy: clamp to [−e, e] (PPO's value clip); gradient 1 strictly inside, 0 "
                "outside (to e: −1 below, +1 above)"),
  };
}

const std::vector<OpInfo>& Table() {
  static const std::vector<OpInfo> table = [] {
    std::vector<OpInfo> rows = BuildTable();
    rows[static_cast<size_t>(Op::kSquaredDiff)].operand_precedence = P::kAdditive;
    METAPG_CHECK(rows.size() == static_cast<size_t>(Op::kCount)) << "op table size";
    for (size_t i = 0; i < rows.size(); ++i) {
      METAPG_CHECK(static_cast<size_t>(rows[i].op) == i) << "op table order at " << rows[i].name;
    }
    return rows;
  }();
  return table;
}

std::optional<Shape> Broadcast(Shape a, Shape b) {
  if (a == b) return a;
  if (a == Shape::kScalar) return b;
  if (b == Shape::kScalar) return a;
  if (a == Shape::kBatch) return b;  // [batch] broadcasts along the trailing axis
  if (b == Shape::kBatch) return a;
  return std::nullopt;  // [batch, action] with [batch, state]
}

std::string Expected(int slot, ValueType got, std::string_view what) {
  return "operand " + std::to_string(slot) + " is " + ToString(got) + ", expected " +
         std::string(what);
}

}  // namespace

const OpInfo& Info(Op op) { return Table()[static_cast<size_t>(op)]; }

std::span<const OpInfo> AllOps() { return Table(); }

std::optional<Op> OpFromName(std::string_view name) {
  static const std::unordered_map<std::string_view, Op> by_name = [] {
    std::unordered_map<std::string_view, Op> map;
    for (const OpInfo& info : Table()) map.emplace(info.name, info.op);
    return map;
  }();
  auto it = by_name.find(name);
  if (it == by_name.end()) return std::nullopt;
  return it->second;
}

namespace {
bool IsDiscreteOnly(Op op) { return op == Op::kQValues || op == Op::kLogProbs || op == Op::kProbs; }
bool IsOnPolicyOnly(Op op) {
  return op == Op::kStateValue || op == Op::kClipRatio || op == Op::kClipEpsilonRange;
}

std::vector<Op> Operations(bool discrete, bool on_policy) {
  std::vector<Op> result;
  for (const OpInfo& info : Table()) {
    if (info.role != OpRole::kOperation) continue;
    if (!discrete && IsDiscreteOnly(info.op)) continue;
    if (!on_policy && IsOnPolicyOnly(info.op)) continue;
    result.push_back(info.op);
  }
  return result;
}
}  // namespace

const std::vector<Op>& OperationOps(ActionSpace space, bool on_policy) {
  static const std::vector<Op> ops[4] = {Operations(false, false), Operations(true, false),
                                         Operations(false, true), Operations(true, true)};
  return ops[(space == ActionSpace::kDiscrete ? 1 : 0) + (on_policy ? 2 : 0)];
}

ValueType InputType(Op op, ActionSpace space) {
  if (space == ActionSpace::kDiscrete) {
    switch (op) {
      case Op::kPolicy:
        return ValueType::PolicyNetwork(space);
      case Op::kQ1:
      case Op::kQ2:
      case Op::kQTarget1:
      case Op::kQTarget2:
        return ValueType::CriticNetwork(space);
      case Op::kAction:
        return ValueType::Action(space);
      default:
        break;
    }
  }
  return Info(op).input_type;
}

bool SlotAccepts(Op op, int slot, ValueType type) {
  switch (Info(op).rule) {
    case R::kInput:
      return false;
    case R::kElementwise:
    case R::kUnary:
      return type.is_tensor();
    case R::kReduceLast:
    case R::kReduceAll:
    case R::kScanLast:
      return type.is_array();
    case R::kDiscountedScan:
      return slot == 0 ? type.is_array() : type.is_scalar();
    case R::kActionDist:
      return slot == 0 ? type.kind == ValueKind::kPolicyNetwork
                       : type == ValueType::Tensor(Shape::kBatchState);
    case R::kQValue:
      if (slot == 0) return type.kind == ValueKind::kCriticNetwork;
      return slot == 1 ? type == ValueType::Tensor(Shape::kBatchState) : type.is_action();
    case R::kSample:
      return type.kind == ValueKind::kDistribution;
    case R::kLogProb:
      return slot == 0 ? type.kind == ValueKind::kDistribution : type.is_action();
    case R::kLoss:
      return type.is_scalar();
    case R::kQValues:
      return slot == 0 ? type == ValueType::CriticNetwork(ActionSpace::kDiscrete)
                       : type == ValueType::Tensor(Shape::kBatchState);
    case R::kPerAction:
      return type == ValueType::Distribution(ActionSpace::kDiscrete);
    case R::kStateValue:
      return slot == 0 ? type.kind == ValueKind::kValueNetwork
                       : type == ValueType::Tensor(Shape::kBatchState);
    case R::kClipScalar:
      return slot == 0 ? type.is_tensor() : type.is_scalar();
  }
  return false;
}

TypeCheck CheckTypes(Op op, std::span<const ValueType> operands) {
  const OpInfo& info = Info(op);
  if (static_cast<int>(operands.size()) != info.arity) {
    return {std::nullopt, "takes " + std::to_string(info.arity) + " operands, got " +
                              std::to_string(operands.size())};
  }
  for (int slot = 0; slot < info.arity; ++slot) {
    const ValueType got = operands[slot];
    if (SlotAccepts(op, slot, got)) continue;
    switch (info.rule) {
      case R::kElementwise:
      case R::kUnary:
        return {std::nullopt, Expected(slot, got, "a tensor")};
      case R::kReduceLast:
      case R::kReduceAll:
      case R::kScanLast:
        return {std::nullopt, Expected(slot, got, "an array (not a scalar)")};
      case R::kDiscountedScan:
        return {std::nullopt, Expected(slot, got, slot == 0 ? "an array" : "a scalar")};
      case R::kActionDist:
        return {std::nullopt,
                Expected(slot, got, slot == 0 ? "the policy network" : "[batch, state]")};
      case R::kQValue:
        // slot 0 passed: the action expected is one of its critic's space
        return {std::nullopt,
                Expected(slot, got,
                         slot == 0   ? "a critic network"
                         : slot == 1 ? "[batch, state]"
                                     : ToString(ValueType::Action(operands[0].space)))};
      case R::kSample:
        return {std::nullopt, Expected(slot, got, "a distribution")};
      case R::kLogProb:
        return {std::nullopt, Expected(slot, got,
                                       slot == 0 ? "a distribution"
                                                 : ToString(ValueType::Action(operands[0].space)))};
      case R::kQValues:
        return {std::nullopt, Expected(slot, got,
                                       slot == 0 ? "a critic network (a value per action): "
                                                   "q_values needs discrete actions"
                                                 : "[batch, state]")};
      case R::kPerAction:
        return {std::nullopt, Expected(slot, got,
                                       "a categorical distribution: " + std::string(info.name) +
                                           " needs discrete actions")};
      case R::kLoss:
        return {std::nullopt, Expected(slot, got, "a scalar")};
      case R::kStateValue:
        return {std::nullopt,
                Expected(slot, got,
                         slot == 0 ? "the state-value network v (on-policy)" : "[batch, state]")};
      case R::kClipScalar:
        return {std::nullopt, Expected(slot, got, slot == 0 ? "a tensor" : "a scalar")};
      case R::kInput:
        break;
    }
    return {std::nullopt, "takes no operands"};
  }
  switch (info.rule) {
    case R::kInput:
      return {info.input_type, ""};
    case R::kElementwise: {
      Shape shape = operands[0].shape;
      for (size_t i = 1; i < operands.size(); ++i) {
        std::optional<Shape> joined = Broadcast(shape, operands[i].shape);
        if (!joined) {
          return {std::nullopt, "operand " + std::to_string(i) + " is " + ToString(operands[i]) +
                                    ", which does not broadcast with " +
                                    ToString(ValueType::Tensor(shape))};
        }
        shape = *joined;
      }
      return {ValueType::Tensor(shape), ""};
    }
    case R::kUnary:
    case R::kScanLast:
    case R::kDiscountedScan:
    case R::kClipScalar:
      return {operands[0], ""};
    case R::kStateValue:
      return {ValueType::Tensor(Shape::kBatch), ""};
    case R::kReduceLast:
      return {
          ValueType::Tensor(operands[0].shape == Shape::kBatch ? Shape::kScalar : Shape::kBatch),
          ""};
    case R::kReduceAll:
    case R::kLoss:
      return {ValueType::Tensor(Shape::kScalar), ""};
    case R::kActionDist:
      return {ValueType::Distribution(operands[0].space), ""};
    case R::kQValue:
    case R::kLogProb: {
      // the action must be of its critic's or distribution's space
      const int slot = info.rule == R::kQValue ? 2 : 1;
      const ValueType want = ValueType::Action(operands[0].space);
      if (operands[slot] != want) {
        return {std::nullopt,
                Expected(slot, operands[slot], ToString(want) + " for a " + ToString(operands[0]))};
      }
      return {ValueType::Tensor(Shape::kBatch), ""};
    }
    case R::kSample:
      return {ValueType::Action(operands[0].space), ""};
    case R::kQValues:
    case R::kPerAction:
      return {ValueType::Tensor(Shape::kBatchActions), ""};
  }
  return {std::nullopt, "unknown type rule"};
}

}  // namespace metapg
