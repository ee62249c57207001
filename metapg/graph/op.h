#pragma once

// The op catalogue: every node a loss graph can hold, in one table. A row gives the op's
// name (as written in graph files), its arity, its type rule, how it prints in equations
// and whether its operands commute. The numeric kernels of each op live in a parallel
// table in metapg/loss (op_kernels.cc); the conformance suite checks the two agree.
//
// Adding an op: one enumerator here, one row in op.cc, one row in loss/op_kernels.cc.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "metapg/graph/value_type.h"

namespace metapg {

enum class Op : int {
  // inputs (App. A), in their fixed order at the start of every graph
  kPolicy,
  kQ1,
  kQ2,
  kQTarget1,
  kQTarget2,
  kState,
  kNextState,
  kAction,
  kReward,
  kDiscount,
  // operations
  kAdd2,
  kAdd3,
  kAdd4,
  kMul2,
  kMul3,
  kSub,
  kDiv,
  kActionDist,
  kQValue,
  kStopGradient,
  kSample,
  kLogProb,
  kMeanLast,
  kSumLast,
  kStdLast,
  kMeanAll,
  kSumAll,
  kStdAll,
  kCumsum,
  kDiscountedCumsum,
  kSquaredDiff,
  kNeg,
  kScale0p1,
  kScale0p01,
  kScale0p5,
  kScale2,
  kMinLast,
  kMaxLast,
  kMin2,
  kMax2,
  kClamp,
  kAbs,
  kSquare,
  kLog,
  kExp,
  kSin,
  kCos,
  kTan,
  kAtan,
  kTanh,
  // outputs
  kPolicyLoss,
  kCriticLoss,
  // optional inputs (graph_inputs.h): present only in graphs for tasks that offer them,
  // right after the ten. Appended here, not among the inputs above, because an op's code
  // seeds its structural hash (and so the sampling noise): the paper's graphs keep theirs.
  kDone,
  // discrete actions only (ops over all actions), appended for the same reason
  kQValues,
  kLogProbs,
  kProbs,
  // the on-policy trainer's inputs (graph_inputs.h) and the ops over them, appended for the
  // same reason
  kValueNet,
  kLogProbOld,
  kValueOld,
  kAdvantage,
  kReturn,
  kClipEpsilon,
  kStateValue,
  kClipRatio,
  kClipEpsilonRange,
  kCount,
};

enum class OpRole { kInput, kOperation, kOutput };

// How an op's result type follows from its operand types.
enum class TypeRule {
  kInput,           // fixed type, no operands
  kElementwise,     // tensors of any shapes that broadcast; result is the broadcast shape
  kUnary,           // any tensor, same shape
  kReduceLast,      // array only: [batch, x] -> [batch], [batch] -> scalar
  kReduceAll,       // array only -> scalar
  kScanLast,        // array only, same shape
  kDiscountedScan,  // (array, scalar discount) -> the array's shape
  // The four below hold in either action space: the network's space decides the
  // distribution's, the distribution's the action's; an action must match its critic's or
  // distribution's space.
  kActionDist,  // (policy network, [batch, state]) -> distribution of the policy's space
  kQValue,      // (critic network, [batch, state], action of its space) -> [batch]
  kSample,      // distribution -> an action of its space
  kLogProb,     // (distribution, action of its space) -> [batch]
  kLoss,        // scalar -> (output)
  // discrete actions only
  kQValues,    // (critic network (a value per action), [batch, state]) -> [batch, actions]
  kPerAction,  // categorical distribution -> [batch, actions]
  // on-policy only
  kStateValue,  // (state-value network, [batch, state]) -> [batch]
  kClipScalar,  // (tensor, scalar) -> the tensor's shape
};

// Binding strength of an op's printed form, for parentheses.
enum class Precedence { kAdditive = 1, kMultiplicative = 2, kUnary = 3, kAtom = 4 };

struct OpInfo {
  Op op;
  std::string_view name;  // as in graph files
  OpRole role;
  int arity;
  TypeRule rule;
  bool commutative;
  // Printing: {0}, {1}, ... are the operands; {0.0} and {0.1} are operand 0's own operands
  // (a log-probability prints its distribution's network and state). Operands inside a
  // function-style form are printed bare; others are parenthesized when they bind looser
  // than `precedence` (or equally loose, for the right operand of - and /).
  std::string_view print;
  Precedence precedence;
  // Precedence its non-delimited operands must reach; usually `precedence`, looser for a
  // form that brackets an infix expression, like (x − y)².
  Precedence operand_precedence;
  // What the op computes, exactly, including its numerically safe form.
  std::string_view doc;
  ValueType input_type = {};  // for inputs only
};

const OpInfo& Info(Op op);
std::span<const OpInfo> AllOps();
// The op with this file name, or nullopt.
std::optional<Op> OpFromName(std::string_view name);
// The ops random generation and mutation may place in a graph of `space`: every kOperation
// row, less the discrete-only ones (q_values, log_probs, probs) for continuous actions, so
// that continuous graphs draw from exactly the paper's list, in its order; and less the
// on-policy ones (state_value, clip_ratio, clip_eps) unless `on_policy`, so that the
// off-policy lists do not change.
const std::vector<Op>& OperationOps(ActionSpace space = ActionSpace::kContinuous,
                                    bool on_policy = false);

// The type of input `op` in a graph for `space`: the networks and a_t follow the space (a
// categorical policy, critics with a value per action, a discrete action index); the other
// inputs are the same in both. The one place the language is adapted to the action space.
ValueType InputType(Op op, ActionSpace space);

// The paper's ten inputs, which every graph holds at indices 0-9. A graph may hold optional
// inputs after them (Graph::num_inputs counts all of its inputs).
inline constexpr int kNumInputs = 10;
inline constexpr int kNumOutputs = 2;

// The kinds each operand slot of an op accepts, before the shape rule is applied; lets
// random generation pick plausible operands without blind rejection.
bool SlotAccepts(Op op, int slot, ValueType type);

// Result type of `op` applied to `operands`, or an error message saying which operand is
// wrong and what was expected. Output ops return a scalar tensor on success.
struct TypeCheck {
  std::optional<ValueType> type;
  std::string error;
};
TypeCheck CheckTypes(Op op, std::span<const ValueType> operands);

// Numeric constants shared by the printed docs and the kernels.
inline constexpr float kDivEpsilon = 1e-6f;  // |denominator| is kept >= this
inline constexpr float kLogEpsilon = 1e-8f;  // log(|x| + eps)
inline constexpr float kStdEpsilon = 1e-8f;  // sqrt(var + eps)
inline constexpr float kClampLow = -1.0f;
inline constexpr float kClampHigh = 1.0f;

}  // namespace metapg
