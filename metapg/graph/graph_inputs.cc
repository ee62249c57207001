#include "metapg/graph/graph_inputs.h"

namespace metapg {

const std::vector<Op>& OptionalInputOps() {
  static const std::vector<Op> ops = {Op::kDone,      Op::kValueNet, Op::kLogProbOld, Op::kValueOld,
                                      Op::kAdvantage, Op::kReturn,   Op::kClipEpsilon};
  return ops;
}

const std::vector<Op>& OnPolicyInputOps() {
  static const std::vector<Op> ops = {Op::kValueNet,  Op::kLogProbOld, Op::kValueOld,
                                      Op::kAdvantage, Op::kReturn,     Op::kClipEpsilon};
  return ops;
}

bool Offers(const GraphInputs& inputs, Op op) {
  if (op == Op::kDone) return inputs.done;
  for (Op on_policy : OnPolicyInputOps()) {
    if (op == on_policy) return inputs.on_policy;
  }
  return false;
}

std::vector<Op> InputOps(const GraphInputs& inputs) {
  std::vector<Op> ops;
  for (int i = 0; i < kNumInputs; ++i) ops.push_back(static_cast<Op>(i));
  for (Op op : OptionalInputOps()) {
    if (Offers(inputs, op)) ops.push_back(op);
  }
  return ops;
}

std::string ToString(const GraphInputs& inputs) {
  std::string text = "the paper's ten inputs";
  if (inputs.done) text += " and done_t";
  if (inputs.on_policy)
    text += " and the on-policy inputs (v, logp_old_t, v_old_t, adv_t, ret_t, eps)";
  return text;
}

}  // namespace metapg
