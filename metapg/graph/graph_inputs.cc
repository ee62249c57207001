#include "metapg/graph/graph_inputs.h"

namespace metapg {

const std::vector<Op>& OptionalInputOps() {
  static const std::vector<Op> ops = {Op::kDone};
  return ops;
}

bool Offers(const GraphInputs& inputs, Op op) { return op == Op::kDone && inputs.done; }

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
  for (Op op : OptionalInputOps()) {
    if (Offers(inputs, op)) text += " and " + std::string(Info(op).name);
  }
  return text;
}

}  // namespace metapg
