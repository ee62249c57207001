// The conformance suite of the op catalogue: every row of metapg/graph/op.h is checked for
// its type rule, its forward value and gradient against LibTorch computing the same
// expression on random inputs, its printing and its JSON round trip. A row without a
// reference here fails the suite, so a new op cannot skip it.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <functional>
#include <map>

#include "metapg/core/rng.h"
#include "metapg/graph/equation_printer.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/op_kernels.h"
#include "metapg/loss/torch_sac_reference.h"
#include "metapg/nn/torch_test_util.h"

namespace metapg {
namespace {

using testing_util::ExpectClose;
using torch::Tensor;
namespace ref = torch_reference;

const ValueType kScalar = ValueType::Tensor(Shape::kScalar);
const ValueType kBatch = ValueType::Tensor(Shape::kBatch);
const ValueType kAction = ValueType::Tensor(Shape::kBatchAction);
const ValueType kState = ValueType::Tensor(Shape::kBatchState);
const Dims kDims{5, 3, 2};  // batch, obs, action: all different, so shape mix-ups show

using Reference = std::function<Tensor(const std::vector<Tensor>&)>;

// The expression each op computes, in LibTorch. Operands arrive as tensors shaped [batch]
// -> {B, 1} for element-wise ops and {B} otherwise; distributions as (loc, scale).
std::map<Op, Reference> References() {
  const double div_eps = kDivEpsilon, log_eps = kLogEpsilon, std_eps = kStdEpsilon;
  auto std_of = [=](const Tensor& x, std::optional<int64_t> dim) {
    const Tensor var =
        dim ? (x - x.mean(*dim, true)).pow(2).mean(*dim) : (x - x.mean()).pow(2).mean();
    return torch::sqrt(var + std_eps);
  };
  return {
      {Op::kAdd2, [](auto& x) { return x[0] + x[1]; }},
      {Op::kAdd3, [](auto& x) { return x[0] + x[1] + x[2]; }},
      {Op::kAdd4, [](auto& x) { return x[0] + x[1] + x[2] + x[3]; }},
      {Op::kMul2, [](auto& x) { return x[0] * x[1]; }},
      {Op::kMul3, [](auto& x) { return x[0] * x[1] * x[2]; }},
      {Op::kSub, [](auto& x) { return x[0] - x[1]; }},
      {Op::kDiv,
       [=](auto& x) { return x[0] / torch::where(x[1] >= 0, x[1] + div_eps, x[1] - div_eps); }},
      {Op::kStopGradient, [](auto& x) { return x[0].detach(); }},
      {Op::kSample, [](auto& x) { return torch::tanh(x[0] + x[1] * x[2]); }},  // loc, scale, ε
      {Op::kLogProb, [](auto& x) { return ref::TanhGaussianLogProb(x[0], x[1], x[2]); }},
      {Op::kMeanLast, [](auto& x) { return x[0].mean(-1); }},
      {Op::kSumLast, [](auto& x) { return x[0].sum(-1); }},
      {Op::kStdLast, [=](auto& x) { return std_of(x[0], -1); }},
      {Op::kMeanAll, [](auto& x) { return x[0].mean(); }},
      {Op::kSumAll, [](auto& x) { return x[0].sum(); }},
      {Op::kStdAll, [=](auto& x) { return std_of(x[0], std::nullopt); }},
      {Op::kCumsum, [](auto& x) { return x[0].cumsum(-1); }},
      {Op::kDiscountedCumsum,
       [](auto& x) {
         const int64_t n = x[0].size(-1);
         std::vector<Tensor> out(n);
         Tensor acc = torch::zeros_like(x[0].select(-1, 0));
         for (int64_t j = n - 1; j >= 0; --j) out[j] = acc = x[0].select(-1, j) + x[1] * acc;
         return torch::stack(out, -1);
       }},
      {Op::kSquaredDiff, [](auto& x) { return (x[0] - x[1]).pow(2); }},
      {Op::kNeg, [](auto& x) { return -x[0]; }},
      {Op::kScale0p1, [](auto& x) { return 0.1f * x[0]; }},
      {Op::kScale0p01, [](auto& x) { return 0.01f * x[0]; }},
      {Op::kScale0p5, [](auto& x) { return 0.5 * x[0]; }},
      {Op::kScale2, [](auto& x) { return 2.0 * x[0]; }},
      {Op::kMinLast, [](auto& x) { return std::get<0>(x[0].min(-1)); }},
      {Op::kMaxLast, [](auto& x) { return std::get<0>(x[0].max(-1)); }},
      {Op::kMin2, [](auto& x) { return torch::minimum(x[0], x[1]); }},
      {Op::kMax2, [](auto& x) { return torch::maximum(x[0], x[1]); }},
      {Op::kClamp, [](auto& x) { return torch::clamp(x[0], kClampLow, kClampHigh); }},
      {Op::kAbs, [](auto& x) { return torch::abs(x[0]); }},
      {Op::kSquare, [](auto& x) { return x[0] * x[0]; }},
      {Op::kLog, [=](auto& x) { return torch::log(torch::abs(x[0]) + log_eps); }},
      {Op::kExp, [](auto& x) { return torch::exp(x[0]); }},
      {Op::kSin, [](auto& x) { return torch::sin(x[0]); }},
      {Op::kCos, [](auto& x) { return torch::cos(x[0]); }},
      {Op::kTan, [](auto& x) { return torch::tan(x[0]); }},
      {Op::kAtan, [](auto& x) { return torch::atan(x[0]); }},
      {Op::kTanh, [](auto& x) { return torch::tanh(x[0]); }},
      // clip(x, 1 ± e) and clip(x, ±e), with e's gradient (−1 below, +1 above)
      {Op::kClipRatio,
       [](auto& x) { return torch::minimum(torch::maximum(x[0], 1 - x[1]), 1 + x[1]); }},
      {Op::kClipEpsilonRange,
       [](auto& x) { return torch::minimum(torch::maximum(x[0], -x[1]), x[1]); }},
      {Op::kPolicyLoss, [](auto& x) { return x[0]; }},
      {Op::kCriticLoss, [](auto& x) { return x[0]; }},
  };
}

// Operand type lists each op is tested on.
std::vector<std::vector<ValueType>> Signatures(Op op) {
  const OpInfo& info = Info(op);
  switch (info.rule) {
    case TypeRule::kElementwise:
      if (info.arity == 2) {
        return {{kAction, kAction},
                {kBatch, kAction},
                {kState, kScalar},
                {kBatch, kBatch},
                {kScalar, kScalar}};
      }
      if (info.arity == 3) return {{kAction, kBatch, kScalar}, {kBatch, kBatch, kBatch}};
      return {{kAction, kBatch, kScalar, kAction}, {kState, kState, kState, kState}};
    case TypeRule::kUnary:
      return {{kAction}, {kBatch}, {kScalar}};
    case TypeRule::kReduceLast:
    case TypeRule::kReduceAll:
    case TypeRule::kScanLast:
      return {{kAction}, {kBatch}, {kState}};
    case TypeRule::kDiscountedScan:
      return {{kAction, kScalar}, {kBatch, kScalar}};
    case TypeRule::kSample:
      return {{ValueType::Distribution()}};
    case TypeRule::kLogProb:
      return {{ValueType::Distribution(), kAction}};
    case TypeRule::kActionDist:
      return {{ValueType::PolicyNetwork(), kState}};
    case TypeRule::kQValue:
      return {{ValueType::CriticNetwork(), kState, kAction}};
    case TypeRule::kLoss:
      return {{kScalar}};
    case TypeRule::kStateValue:
      return {{ValueType::ValueNetwork(), kState}};
    case TypeRule::kClipScalar:
      return {{kBatch, kScalar}, {kAction, kScalar}, {kScalar, kScalar}};
    case TypeRule::kQValues:
    case TypeRule::kPerAction:
    case TypeRule::kInput:
      return {};
  }
  return {};
}

// Values drawn where each op is well-conditioned (tan away from its poles, clamp away from
// its corners, division away from zero).
double Draw(Op op, int slot, Rng& rng) {
  switch (op) {
    case Op::kTan:
      return rng.Uniform(-1.2, 1.2);
    case Op::kDiv:
      if (slot == 1) return (rng.Bernoulli(0.5) ? 1 : -1) * rng.Uniform(0.3, 2.0);
      return rng.Normal();
    case Op::kExp:
      return rng.Uniform(-2, 2);
    case Op::kDiscountedCumsum:
      return slot == 1 ? rng.Uniform(0.5, 1.0) : rng.Normal();
    case Op::kClipRatio:  // ratios on both sides of [1 − e, 1 + e]
      return slot == 1 ? rng.Uniform(0.1, 0.4) : rng.Uniform(0.0, 2.0);
    case Op::kClipEpsilonRange:
      return slot == 1 ? rng.Uniform(0.1, 0.4) : rng.Normal();
    default:
      return 1.5 * rng.Normal();
  }
}

Value MakeValue(ValueType type) {
  Value v;
  v.type = type;
  if (type.is_tensor()) {
    v.data = Matrix(RowsOf(type.shape, kDims), ColsOf(type.shape, kDims));
  } else if (type.kind == ValueKind::kDistribution) {
    v.data = Matrix(kDims.batch, kDims.action);
    v.scale = Matrix(kDims.batch, kDims.action);
    v.d_scale = Matrix(kDims.batch, kDims.action);
  }
  v.grad = Matrix(v.data.rows(), v.data.cols());
  return v;
}

std::vector<int64_t> TorchShape(const Value& v, bool elementwise) {
  switch (v.type.shape) {
    case Shape::kScalar:
      return {};
    case Shape::kBatch:
      return elementwise ? std::vector<int64_t>{kDims.batch, 1} : std::vector<int64_t>{kDims.batch};
    default:
      return {v.data.rows(), v.data.cols()};
  }
}

Tensor Leaf(const float* data, std::vector<int64_t> shape) {
  return testing_util::ToTorch(data, shape).requires_grad_(true);
}

void ExpectGradient(const float* ours, const Tensor& leaf, const std::string& what) {
  const Tensor g = leaf.grad().defined() ? leaf.grad() : torch::zeros_like(leaf);
  ExpectClose(ours, g, 2e-5, what);
}

// Runs one op on random operands of the given types and compares with LibTorch.
void CheckOp(Op op, const std::vector<ValueType>& types, const Reference& reference,
             uint64_t seed) {
  const OpInfo& info = Info(op);
  const std::string what = std::string(info.name) + " on (" + [&] {
    std::string s;
    for (const ValueType& t : types) s += (s.empty() ? "" : ", ") + ToString(t);
    return s;
  }() + ")";
  SCOPED_TRACE(what);
  const TypeCheck check = CheckTypes(op, types);
  ASSERT_TRUE(check.type.has_value()) << check.error;
  Rng rng(seed);
  const bool elementwise = info.rule == TypeRule::kElementwise || info.rule == TypeRule::kUnary ||
                           info.rule == TypeRule::kClipScalar;

  // networks for the network ops
  const Mlp policy({kDims.obs, {8}, 2 * kDims.action});
  const Mlp critic({kDims.obs + kDims.action, {8}, 1});
  const Mlp value({kDims.obs, {8}, 1, Activation::kTanh});
  std::vector<float> policy_params(policy.parameter_count()),
      critic_params(critic.parameter_count()), value_params(value.parameter_count());
  policy.Initialize(policy_params.data(), rng);
  critic.Initialize(critic_params.data(), rng);
  NetworkBinding networks{
      &policy, &critic, policy_params.data(), {critic_params.data(), nullptr, nullptr, nullptr}};
  if (op == Op::kStateValue) {
    value.Initialize(value_params.data(), rng);
    networks.value = &value;
    networks.value_params = value_params.data();
  }

  std::vector<Value> operands;
  std::vector<int> operand_nodes;
  std::vector<Tensor> torch_operands;
  std::vector<std::pair<const float*, Tensor>> leaves;  // our gradient buffer, torch leaf
  for (size_t slot = 0; slot < types.size(); ++slot) operands.push_back(MakeValue(types[slot]));
  Tensor network_leaf;
  for (size_t slot = 0; slot < types.size(); ++slot) {
    Value& v = operands[slot];
    if (v.type.kind == ValueKind::kPolicyNetwork || v.type.kind == ValueKind::kCriticNetwork ||
        v.type.kind == ValueKind::kValueNetwork) {
      operand_nodes.push_back(
          static_cast<int>(v.type.kind == ValueKind::kPolicyNetwork   ? Op::kPolicy
                           : v.type.kind == ValueKind::kCriticNetwork ? Op::kQ1
                                                                      : Op::kValueNet));
      continue;
    }
    operand_nodes.push_back(-1);
    for (size_t i = 0; i < v.data.size(); ++i) v.data.data()[i] = Draw(op, slot, rng);
    if (op == Op::kLogProb && slot == 1) {
      // actions inside, at the ±0.999 boundary, in both tails and at ±1.
      const float special[] = {0.9995f, -0.9995f, 1.0f, -1.0f, 0.999f, -0.3f};
      for (size_t i = 0; i < v.data.size(); ++i) {
        v.data.data()[i] = i < 6 ? special[i] : static_cast<float>(rng.Uniform(-0.98, 0.98));
      }
    }
    if (v.type.kind == ValueKind::kDistribution) {
      for (size_t i = 0; i < v.scale.size(); ++i) v.scale.data()[i] = rng.Uniform(0.2, 1.5);
      Tensor loc = Leaf(v.data.data(), {kDims.batch, kDims.action});
      Tensor scale = Leaf(v.scale.data(), {kDims.batch, kDims.action});
      torch_operands.push_back(loc);
      torch_operands.push_back(scale);
      leaves.push_back({v.grad.data(), loc});
      leaves.push_back({v.d_scale.data(), scale});
      continue;
    }
    Tensor t = Leaf(v.data.data(), TorchShape(v, elementwise));
    torch_operands.push_back(t);
    leaves.push_back({v.grad.data(), t});
  }

  Value out = MakeValue(*check.type);
  if (op == Op::kSample) {
    out.noise = Matrix(kDims.batch, kDims.action);
    for (size_t i = 0; i < out.noise.size(); ++i) out.noise.data()[i] = rng.Normal();
    torch_operands.push_back(testing_util::ToTorch(out.noise.data(), {kDims.batch, kDims.action}));
  }
  if (op == Op::kActionDist) {
    out.workspace = std::make_unique<MlpWorkspace>(policy, kDims.batch);
    out.d_net_out = Matrix(kDims.batch, 2 * kDims.action);
  }
  if (op == Op::kStateValue) out.workspace = std::make_unique<MlpWorkspace>(value, kDims.batch);
  if (op == Op::kQValue) {
    out.workspace = std::make_unique<MlpWorkspace>(critic, kDims.batch);
    out.net_input = Matrix(kDims.batch, kDims.obs + kDims.action);
    out.d_net_input = Matrix(kDims.batch, kDims.obs + kDims.action);
  }
  std::vector<Value*> operand_ptrs;
  for (Value& v : operands) operand_ptrs.push_back(&v);
  std::vector<float> param_grad(
      std::max({policy.parameter_count(), critic.parameter_count(), value.parameter_count()}),
      0.0f);
  const bool is_network_op = op == Op::kActionDist || op == Op::kQValue || op == Op::kStateValue;
  bool needs[4] = {true, true, true, true};
  if (is_network_op) needs[0] = false;
  OpContext context{out,
                    operand_ptrs,
                    operand_nodes,
                    networks,
                    std::span<const bool>(needs, types.size()),
                    is_network_op ? param_grad.data() : nullptr};
  ASSERT_NE(Kernel(op).forward, nullptr);
  Kernel(op).forward(context);

  // the reference's value and its gradient under a random adjoint
  Tensor expected, expected_scale;
  if (op == Op::kActionDist) {
    network_leaf = Leaf(policy_params.data(), {static_cast<int64_t>(policy.parameter_count())});
    const ref::Distribution d = ref::PolicyDistribution(policy, network_leaf, torch_operands[0]);
    expected = d.loc;
    expected_scale = d.scale;
  } else if (op == Op::kQValue) {
    network_leaf = Leaf(critic_params.data(), {static_cast<int64_t>(critic.parameter_count())});
    expected = ref::QValue(critic, network_leaf, torch_operands[0], torch_operands[1]);
  } else if (op == Op::kStateValue) {
    network_leaf = Leaf(value_params.data(), {static_cast<int64_t>(value.parameter_count())});
    expected = ref::MlpForward(value, network_leaf, torch_operands[0]).squeeze(1);
  } else {
    expected = reference(torch_operands);
  }
  ExpectClose(out.data.data(), expected, 2e-5, "value");
  if (expected_scale.defined()) ExpectClose(out.scale.data(), expected_scale, 2e-5, "scale");

  for (size_t i = 0; i < out.grad.size(); ++i) out.grad.data()[i] = rng.Normal();
  Tensor adjoint = testing_util::ToTorch(out.grad.data(), {static_cast<int64_t>(out.grad.size())});
  Tensor objective = (expected.reshape({-1}) * adjoint).sum();
  if (expected_scale.defined()) {
    for (size_t i = 0; i < out.d_scale.size(); ++i) out.d_scale.data()[i] = rng.Normal();
    objective = objective + (expected_scale.reshape({-1}) *
                             testing_util::ToTorch(out.d_scale.data(),
                                                   {static_cast<int64_t>(out.d_scale.size())}))
                                .sum();
  }
  if (objective.requires_grad()) objective.backward();
  Kernel(op).backward(context);
  for (size_t k = 0; k < leaves.size(); ++k) {
    ExpectGradient(leaves[k].first, leaves[k].second,
                   "gradient of operand leaf " + std::to_string(k));
  }
  if (network_leaf.defined()) ExpectGradient(param_grad.data(), network_leaf, "parameter gradient");
}

TEST(OpConformanceTest, EveryOpMatchesLibTorchInValueAndGradient) {
  torch::set_num_threads(1);
  const std::map<Op, Reference> references = References();
  uint64_t seed = 1;
  const std::vector<Op>& discrete = OperationOps(ActionSpace::kDiscrete);
  for (const OpInfo& info : AllOps()) {
    if (info.role == OpRole::kInput) continue;
    // the discrete-only ops have no continuous kernel: discrete_oracle_test.cc checks them,
    // and every discrete kernel, with a completeness check of its own
    if (std::find(OperationOps().begin(), OperationOps().end(), info.op) == OperationOps().end() &&
        std::find(discrete.begin(), discrete.end(), info.op) != discrete.end()) {
      continue;
    }
    const bool network_op =
        info.op == Op::kActionDist || info.op == Op::kQValue || info.op == Op::kStateValue;
    auto it = references.find(info.op);
    ASSERT_TRUE(network_op || it != references.end())
        << "op '" << info.name << "' has no LibTorch reference in the conformance suite";
    const std::vector<std::vector<ValueType>> signatures = Signatures(info.op);
    ASSERT_FALSE(signatures.empty()) << info.name;
    for (const auto& types : signatures) {
      CheckOp(info.op, types, network_op ? Reference() : it->second, seed++);
    }
  }
}

TEST(OpConformanceTest, TypeRulesRejectWhatThePaperRejects) {
  for (const OpInfo& info : AllOps()) {
    if (info.role == OpRole::kInput) continue;
    // a network in place of every tensor operand is rejected
    for (const auto& types : Signatures(info.op)) {
      for (size_t slot = 0; slot < types.size(); ++slot) {
        if (!types[slot].is_tensor()) continue;
        std::vector<ValueType> wrong = types;
        wrong[slot] = ValueType::CriticNetwork();
        EXPECT_FALSE(CheckTypes(info.op, wrong).type.has_value()) << info.name << " slot " << slot;
        wrong[slot] = ValueType::Distribution();
        EXPECT_FALSE(CheckTypes(info.op, wrong).type.has_value()) << info.name << " slot " << slot;
      }
    }
  }
}

// Every op placed over SAC's nodes prints with its operands, and survives a file round trip.
TEST(OpConformanceTest, EveryOpPrintsAndRoundTripsThroughAGraphFile) {
  const Graph sac = SacGraph();
  std::vector<ValueType> types = Validate(sac);
  const int first_output = sac.size() - kNumOutputs;
  types.resize(first_output);
  for (Op op : OperationOps()) {
    const OpInfo& info = Info(op);
    bool placed = false;
    for (const auto& signature : Signatures(op)) {
      std::vector<int> inputs;
      for (const ValueType& want : signature) {
        for (int i = 0; i < first_output; ++i) {
          if (types[i] == want) {
            inputs.push_back(i);
            break;
          }
        }
      }
      if (inputs.size() != signature.size()) continue;
      Graph g = Graph::WithInputs();
      for (int i = kNumInputs; i < first_output; ++i) g.Add(sac.node(i).op, sac.node(i).inputs);
      const int node = g.Add(op, inputs);
      g.AddOutputs(17, 34);
      Validate(g);
      EXPECT_EQ(GraphFromJson(GraphToJson(g), "mem"), g) << info.name;
      const std::string printed = PrintExpression(g, node);
      for (int from : inputs) {
        if (!types[from].is_tensor()) continue;
        EXPECT_NE(printed.find(PrintExpression(g, from)), std::string::npos)
            << info.name << " printed as " << printed;
      }
      placed = true;
      break;
    }
    EXPECT_TRUE(placed) << info.name;
  }
}

}  // namespace
}  // namespace metapg
