#include "metapg/loss/op_kernels.h"

#include <cmath>
#include <cstring>
#include <vector>

#include "metapg/core/check.h"
#include "metapg/loss/discrete_kernels.h"
#include "metapg/loss/gaussian_kernels.h"
#include "metapg/nn/mlp.h"
#include "metapg/nn/tanh_gaussian.h"

namespace metapg {
namespace {

// ---- element-wise ops ---------------------------------------------------------------------

// Reads operand `v` broadcast to the output's rows x cols.
struct View {
  const float* data;
  float* grad;
  int row_stride;
  int col_stride;
  float at(int i, int j) const { return data[i * row_stride + j * col_stride]; }
  float& grad_at(int i, int j) const { return grad[i * row_stride + j * col_stride]; }
};

View Broadcast(Value& v, const Value& out) {
  const int cols = v.data.cols();
  return {v.data.data(), v.grad.data(), v.data.rows() == 1 ? 0 : cols, cols == 1 ? 0 : 1};
}

template <class T>
void UnaryForward(OpContext& c) {
  const float* x = c.in[0]->data.data();
  float* y = c.out.data.data();
  const size_t n = c.out.data.size();
  for (size_t i = 0; i < n; ++i) y[i] = T::F(x[i]);
}

template <class T>
void UnaryBackward(OpContext& c) {
  if (!c.operand_needs_grad[0]) return;
  const float* x = c.in[0]->data.data();
  const float* y = c.out.data.data();
  const float* gy = c.out.grad.data();
  float* gx = c.in[0]->grad.data();
  const size_t n = c.out.data.size();
  for (size_t i = 0; i < n; ++i) gx[i] += gy[i] * T::D(x[i], y[i]);
}

template <class T>
void BinaryForward(OpContext& c) {
  const View a = Broadcast(*c.in[0], c.out), b = Broadcast(*c.in[1], c.out);
  const int rows = c.out.data.rows(), cols = c.out.data.cols();
  float* y = c.out.data.data();
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) y[i * cols + j] = T::F(a.at(i, j), b.at(i, j));
  }
}

template <class T>
void BinaryBackward(OpContext& c) {
  const View a = Broadcast(*c.in[0], c.out), b = Broadcast(*c.in[1], c.out);
  const int rows = c.out.data.rows(), cols = c.out.data.cols();
  const float* y = c.out.data.data();
  const float* gy = c.out.grad.data();
  // an operand used twice (x − x) must take both adjoints, so no early exits per side.
  for (int slot = 0; slot < 2; ++slot) {
    if (!c.operand_needs_grad[slot]) continue;
    const View& target = slot == 0 ? a : b;
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const int k = i * cols + j;
        const float d =
            slot == 0 ? T::Da(a.at(i, j), b.at(i, j), y[k]) : T::Db(a.at(i, j), b.at(i, j), y[k]);
        target.grad_at(i, j) += gy[k] * d;
      }
    }
  }
}

// n-ary sums and products are computed in double and rounded once, so the result does not
// depend on operand order (the canonical form sorts them, this makes it exact regardless).
template <bool kProduct>
void NaryForward(OpContext& c) {
  const int n = static_cast<int>(c.in.size());
  std::array<View, 4> v;
  for (int k = 0; k < n; ++k) v[k] = Broadcast(*c.in[k], c.out);
  const int rows = c.out.data.rows(), cols = c.out.data.cols();
  float* y = c.out.data.data();
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      double acc = kProduct ? 1.0 : 0.0;
      for (int k = 0; k < n; ++k) {
        acc = kProduct ? acc * v[k].at(i, j) : acc + v[k].at(i, j);
      }
      y[i * cols + j] = static_cast<float>(acc);
    }
  }
}

template <bool kProduct>
void NaryBackward(OpContext& c) {
  const int n = static_cast<int>(c.in.size());
  std::array<View, 4> v;
  for (int k = 0; k < n; ++k) v[k] = Broadcast(*c.in[k], c.out);
  const int rows = c.out.data.rows(), cols = c.out.data.cols();
  const float* gy = c.out.grad.data();
  for (int slot = 0; slot < n; ++slot) {
    if (!c.operand_needs_grad[slot]) continue;
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        double d = 1.0;
        if (kProduct) {
          for (int k = 0; k < n; ++k) d = k == slot ? d : d * v[k].at(i, j);
        }
        v[slot].grad_at(i, j) += static_cast<float>(gy[i * cols + j] * d);
      }
    }
  }
}

struct Add {
  static float F(float a, float b) { return a + b; }
  static float Da(float, float, float) { return 1.0f; }
  static float Db(float, float, float) { return 1.0f; }
};
struct Mul {
  static float F(float a, float b) { return a * b; }
  static float Da(float, float b, float) { return b; }
  static float Db(float a, float, float) { return a; }
};
struct Sub {
  static float F(float a, float b) { return a - b; }
  static float Da(float, float, float) { return 1.0f; }
  static float Db(float, float, float) { return -1.0f; }
};
struct Div {
  static float Den(float b) { return b + std::copysign(kDivEpsilon, b); }
  static float F(float a, float b) { return a / Den(b); }
  static float Da(float, float b, float) { return 1.0f / Den(b); }
  static float Db(float, float b, float y) { return -y / Den(b); }
};
struct SquaredDiff {
  static float F(float a, float b) { return (a - b) * (a - b); }
  static float Da(float a, float b, float) { return 2.0f * (a - b); }
  static float Db(float a, float b, float) { return -2.0f * (a - b); }
};
struct Min2 {
  static float F(float a, float b) { return a < b ? a : b; }
  static float Da(float a, float b, float) { return a < b ? 1.0f : (a == b ? 0.5f : 0.0f); }
  static float Db(float a, float b, float) { return b < a ? 1.0f : (a == b ? 0.5f : 0.0f); }
};
struct Max2 {
  static float F(float a, float b) { return a > b ? a : b; }
  static float Da(float a, float b, float) { return a > b ? 1.0f : (a == b ? 0.5f : 0.0f); }
  static float Db(float a, float b, float) { return b > a ? 1.0f : (a == b ? 0.5f : 0.0f); }
};

// PPO's clips with the scalar coefficient e as the second operand (broadcast).
struct ClipRatio {
  static float F(float x, float e) {
    const float low = 1.0f - e, high = 1.0f + e;
    return x < low ? low : (x > high ? high : x);
  }
  static float Da(float x, float e, float) { return x > 1.0f - e && x < 1.0f + e ? 1.0f : 0.0f; }
  static float Db(float x, float e, float) {
    return x < 1.0f - e ? -1.0f : (x > 1.0f + e ? 1.0f : 0.0f);
  }
};
struct ClipEpsilon {
  static float F(float x, float e) { return x < -e ? -e : (x > e ? e : x); }
  static float Da(float x, float e, float) { return x > -e && x < e ? 1.0f : 0.0f; }
  static float Db(float x, float e, float) { return x < -e ? -1.0f : (x > e ? 1.0f : 0.0f); }
};

template <int kNumerator, int kDenominator>
struct Scale {
  static constexpr float kFactor = static_cast<float>(kNumerator) / kDenominator;
  static float F(float x) { return kFactor * x; }
  static float D(float, float) { return kFactor; }
};
struct Identity {
  static float F(float x) { return x; }
  static float D(float, float) { return 1.0f; }
};
float Sign(float x) { return x > 0.0f ? 1.0f : (x < 0.0f ? -1.0f : 0.0f); }
struct Clamp {
  static float F(float x) { return x < kClampLow ? kClampLow : (x > kClampHigh ? kClampHigh : x); }
  static float D(float x, float) { return x > kClampLow && x < kClampHigh ? 1.0f : 0.0f; }
};
struct Abs {
  static float F(float x) { return std::fabs(x); }
  static float D(float x, float) { return Sign(x); }
};
struct Square {
  static float F(float x) { return x * x; }
  static float D(float x, float) { return 2.0f * x; }
};
struct Log {
  static float F(float x) { return std::log(std::fabs(x) + kLogEpsilon); }
  static float D(float x, float) { return Sign(x) / (std::fabs(x) + kLogEpsilon); }
};
struct Exp {
  static float F(float x) { return std::exp(x); }
  static float D(float, float y) { return y; }
};
struct Sin {
  static float F(float x) { return std::sin(x); }
  static float D(float x, float) { return std::cos(x); }
};
struct Cos {
  static float F(float x) { return std::cos(x); }
  static float D(float x, float) { return -std::sin(x); }
};
struct Tan {
  static float F(float x) { return std::tan(x); }
  static float D(float, float y) { return 1.0f + y * y; }
};
struct Atan {
  static float F(float x) { return std::atan(x); }
  static float D(float x, float) { return 1.0f / (1.0f + x * x); }
};
struct Tanh {
  static float F(float x) { return std::tanh(x); }
  static float D(float, float y) { return 1.0f - y * y; }
};

void StopGradientBackward(OpContext&) {}  // by definition

// ---- reductions and scans over the last axis, or over everything ----------------------------

// Lanes x length view of operand 0 for ops over the last axis; `whole` treats it as one lane.
struct Lanes {
  int lanes;
  int length;
};
Lanes LanesOf(const Value& v, bool whole) {
  if (whole) return {1, static_cast<int>(v.data.size())};
  return {v.lanes(), v.lane_length()};
}

enum class Reduce { kSum, kMean, kStd, kMin, kMax };

template <Reduce kKind, bool kWhole>
void ReduceForward(OpContext& c) {
  const Lanes l = LanesOf(*c.in[0], kWhole);
  const float* x = c.in[0]->data.data();
  float* y = c.out.data.data();
  for (int lane = 0; lane < l.lanes; ++lane) {
    const float* row = x + static_cast<size_t>(lane) * l.length;
    double acc = 0.0;
    if constexpr (kKind == Reduce::kMin || kKind == Reduce::kMax) {
      float best = row[0];
      for (int j = 1; j < l.length; ++j) {
        best = kKind == Reduce::kMin ? std::min(best, row[j]) : std::max(best, row[j]);
      }
      y[lane] = best;
      continue;
    }
    for (int j = 0; j < l.length; ++j) acc += row[j];
    if constexpr (kKind == Reduce::kSum) {
      y[lane] = static_cast<float>(acc);
    } else if constexpr (kKind == Reduce::kMean) {
      y[lane] = static_cast<float>(acc / l.length);
    } else {
      const double mean = acc / l.length;
      double var = 0.0;
      for (int j = 0; j < l.length; ++j) var += (row[j] - mean) * (row[j] - mean);
      y[lane] = static_cast<float>(std::sqrt(var / l.length + kStdEpsilon));
    }
  }
}

template <Reduce kKind, bool kWhole>
void ReduceBackward(OpContext& c) {
  if (!c.operand_needs_grad[0]) return;
  const Lanes l = LanesOf(*c.in[0], kWhole);
  const float* x = c.in[0]->data.data();
  float* gx = c.in[0]->grad.data();
  const float* y = c.out.data.data();
  const float* gy = c.out.grad.data();
  for (int lane = 0; lane < l.lanes; ++lane) {
    const size_t base = static_cast<size_t>(lane) * l.length;
    if constexpr (kKind == Reduce::kSum || kKind == Reduce::kMean) {
      const float g = kKind == Reduce::kSum ? gy[lane] : gy[lane] / l.length;
      for (int j = 0; j < l.length; ++j) gx[base + j] += g;
    } else if constexpr (kKind == Reduce::kStd) {
      double mean = 0.0;
      for (int j = 0; j < l.length; ++j) mean += x[base + j];
      mean /= l.length;
      const double g = static_cast<double>(gy[lane]) / (l.length * static_cast<double>(y[lane]));
      for (int j = 0; j < l.length; ++j)
        gx[base + j] += static_cast<float>(g * (x[base + j] - mean));
    } else {
      for (int j = 0; j < l.length; ++j) {
        if (x[base + j] == y[lane]) {  // the first extremum takes the gradient
          gx[base + j] += gy[lane];
          break;
        }
      }
    }
  }
}

// A [batch] value's scan runs along the batch axis; when the batch is a set of trajectories
// in time order (OpContext::segment_ends) it restarts after every row that ends a segment.
// Scans over a row's last axis ([batch, X]) never see segment ends.
const float* SegmentEnds(const OpContext& c) {
  return c.in[0]->type.shape == Shape::kBatch ? c.segment_ends : nullptr;
}

// y_j = x_j + y_(j-1), from the start of each lane (or segment).
void CumsumForward(OpContext& c) {
  const Lanes l = LanesOf(*c.in[0], false);
  const float* x = c.in[0]->data.data();
  const float* ends = SegmentEnds(c);
  float* y = c.out.data.data();
  for (int lane = 0; lane < l.lanes; ++lane) {
    const size_t base = static_cast<size_t>(lane) * l.length;
    double acc = 0.0;
    for (int j = 0; j < l.length; ++j) {
      if (ends != nullptr && j > 0 && ends[j - 1] != 0.0f) acc = 0.0;
      y[base + j] = static_cast<float>(acc += x[base + j]);
    }
  }
}

void CumsumBackward(OpContext& c) {
  if (!c.operand_needs_grad[0]) return;
  const Lanes l = LanesOf(*c.in[0], false);
  const float* gy = c.out.grad.data();
  const float* ends = SegmentEnds(c);
  float* gx = c.in[0]->grad.data();
  for (int lane = 0; lane < l.lanes; ++lane) {
    const size_t base = static_cast<size_t>(lane) * l.length;
    double acc = 0.0;
    for (int j = l.length - 1; j >= 0; --j) {
      if (ends != nullptr && ends[j] != 0.0f) acc = 0.0;
      gx[base + j] += static_cast<float>(acc += gy[base + j]);
    }
  }
}

// y_j = x_j + d·y_(j+1), from the end of each lane (a discounted return); with segment ends,
// y_j = x_j at a segment's last row (no bootstrap past it).
void DiscountedCumsumForward(OpContext& c) {
  const Lanes l = LanesOf(*c.in[0], false);
  const float* x = c.in[0]->data.data();
  const double d = c.in[1]->data.data()[0];
  const float* ends = SegmentEnds(c);
  float* y = c.out.data.data();
  for (int lane = 0; lane < l.lanes; ++lane) {
    const size_t base = static_cast<size_t>(lane) * l.length;
    double acc = 0.0;
    for (int j = l.length - 1; j >= 0; --j) {
      if (ends != nullptr && ends[j] != 0.0f) acc = 0.0;
      acc = x[base + j] + d * acc;
      y[base + j] = static_cast<float>(acc);
    }
  }
}

void DiscountedCumsumBackward(OpContext& c) {
  const Lanes l = LanesOf(*c.in[0], false);
  const double d = c.in[1]->data.data()[0];
  const float* ends = SegmentEnds(c);
  const float* y = c.out.data.data();
  const float* gy = c.out.grad.data();
  double g_discount = 0.0;
  for (int lane = 0; lane < l.lanes; ++lane) {
    const size_t base = static_cast<size_t>(lane) * l.length;
    double total = 0.0;  // adjoint of y_j including what flows back from y_(j-1)
    for (int j = 0; j < l.length; ++j) {
      // y_(j-1) reads y_j only inside one segment
      if (ends != nullptr && j > 0 && ends[j - 1] != 0.0f) total = 0.0;
      total = gy[base + j] + d * total;
      if (c.operand_needs_grad[0]) c.in[0]->grad.data()[base + j] += static_cast<float>(total);
      const bool continues = j + 1 < l.length && (ends == nullptr || ends[j] == 0.0f);
      if (continues) g_discount += total * y[base + j + 1];
    }
  }
  if (c.operand_needs_grad[1]) c.in[1]->grad.data()[0] += static_cast<float>(g_discount);
}

// ---- the policy, the critics and distributions ------------------------------------------------

void ActionDistForward(OpContext& c) {
  const Value& state = *c.in[1];
  const int batch = state.data.rows();
  const int action_dim = c.out.data.cols();
  MlpForward(*c.networks.policy, c.networks.policy_params, state.data.data(), batch,
             *c.out.workspace);
  PolicyHeadForward(c.out.workspace->output(), batch, action_dim, c.out.data.data(),
                    c.out.scale.data());
}

void ActionDistBackward(OpContext& c) {
  Value& state = *c.in[1];
  const int batch = state.data.rows();
  const int action_dim = c.out.data.cols();
  c.out.d_net_out.SetZero();
  PolicyHeadBackward(c.out.workspace->output(), c.out.grad.data(), c.out.d_scale.data(), batch,
                     action_dim, c.out.d_net_out.data());
  MlpBackward(*c.networks.policy, c.networks.policy_params, state.data.data(),
              c.out.d_net_out.data(), *c.out.workspace, c.param_grad,
              c.operand_needs_grad[1] ? state.grad.data() : nullptr, c.param_grad_write);
}

const float* CriticParams(const OpContext& c) {
  const int which = c.operand_nodes[0] - static_cast<int>(Op::kQ1);
  METAPG_CHECK(which >= 0 && which < 4) << "q_value operand 0 must be a critic input";
  return c.networks.critic_params[which];
}

void QValueForward(OpContext& c) {
  const Value& state = *c.in[1];
  const Value& action = *c.in[2];
  const int batch = state.data.rows(), obs = state.data.cols(), act = action.data.cols();
  float* input = c.out.net_input.data();
  for (int i = 0; i < batch; ++i) {
    std::memcpy(input + i * (obs + act), state.data.data() + i * obs, obs * sizeof(float));
    std::memcpy(input + i * (obs + act) + obs, action.data.data() + i * act, act * sizeof(float));
  }
  MlpForward(*c.networks.critic, CriticParams(c), input, batch, *c.out.workspace);
  std::memcpy(c.out.data.data(), c.out.workspace->output(), batch * sizeof(float));
}

void QValueBackward(OpContext& c) {
  Value& state = *c.in[1];
  Value& action = *c.in[2];
  const bool want_input = c.operand_needs_grad[1] || c.operand_needs_grad[2];
  if (want_input) c.out.d_net_input.SetZero();
  MlpBackward(*c.networks.critic, CriticParams(c), c.out.net_input.data(), c.out.grad.data(),
              *c.out.workspace, c.param_grad, want_input ? c.out.d_net_input.data() : nullptr,
              c.param_grad_write);
  if (!want_input) return;
  const int batch = state.data.rows(), obs = state.data.cols(), act = action.data.cols();
  const float* d_input = c.out.d_net_input.data();
  for (int i = 0; i < batch; ++i) {
    const float* row = d_input + i * (obs + act);
    if (c.operand_needs_grad[1]) {
      for (int j = 0; j < obs; ++j) state.grad.data()[i * obs + j] += row[j];
    }
    if (c.operand_needs_grad[2]) {
      for (int j = 0; j < act; ++j) action.grad.data()[i * act + j] += row[obs + j];
    }
  }
}

// v(s): the on-policy state-value network, one value per row.
void StateValueForward(OpContext& c) {
  const Value& state = *c.in[1];
  const int batch = state.data.rows();
  METAPG_CHECK(c.networks.value != nullptr) << "state_value without a value network";
  MlpForward(*c.networks.value, c.networks.value_params, state.data.data(), batch,
             *c.out.workspace);
  std::memcpy(c.out.data.data(), c.out.workspace->output(), batch * sizeof(float));
}

void StateValueBackward(OpContext& c) {
  Value& state = *c.in[1];
  MlpBackward(*c.networks.value, c.networks.value_params, state.data.data(), c.out.grad.data(),
              *c.out.workspace, c.param_grad, c.operand_needs_grad[1] ? state.grad.data() : nullptr,
              c.param_grad_write);
}

void SampleForward(OpContext& c) {
  const Value& dist = *c.in[0];
  TanhGaussianSample(dist.data.data(), dist.scale.data(), c.out.noise.data(),
                     static_cast<int>(c.out.data.size()), c.out.data.data());
}

void SampleBackward(OpContext& c) {
  if (!c.operand_needs_grad[0]) return;
  Value& dist = *c.in[0];
  TanhGaussianSampleBackward(c.out.data.data(), c.out.noise.data(), c.out.grad.data(),
                             static_cast<int>(c.out.data.size()), dist.grad.data(),
                             dist.d_scale.data());
}

void LogProbForward(OpContext& c) {
  const Value& dist = *c.in[0];
  const Value& action = *c.in[1];
  TanhGaussianLogProb(dist.data.data(), dist.scale.data(), action.data.data(), action.data.rows(),
                      action.data.cols(), c.out.data.data());
}

void LogProbBackward(OpContext& c) {
  Value& dist = *c.in[0];
  Value& action = *c.in[1];
  const bool to_dist = c.operand_needs_grad[0];
  TanhGaussianLogProbBackward(dist.data.data(), dist.scale.data(), action.data.data(),
                              c.out.grad.data(), action.data.rows(), action.data.cols(),
                              to_dist ? dist.grad.data() : nullptr,
                              to_dist ? dist.d_scale.data() : nullptr,
                              c.operand_needs_grad[1] ? action.grad.data() : nullptr);
}

// Discrete-only ops never type-check in a continuous graph; Kernel(op, kDiscrete) has theirs.
void DiscreteOnly(OpContext&) {
  METAPG_CHECK(false) << "a discrete-only op ran with the continuous kernels";
}

void OutputForward(OpContext& c) { c.out.data.data()[0] = c.in[0]->data.data()[0]; }
void OutputBackward(OpContext& c) {
  if (c.operand_needs_grad[0]) c.in[0]->grad.data()[0] += c.out.grad.data()[0];
}

// ---- the table ---------------------------------------------------------------------------------

std::vector<OpKernel> BuildKernels() {
  std::vector<OpKernel> k;
  for (int i = 0; i < kNumInputs; ++i) k.push_back({static_cast<Op>(i), nullptr, nullptr});
  auto add = [&](Op op, KernelFn forward, KernelFn backward) {
    k.push_back({op, forward, backward});
  };
  add(Op::kAdd2, BinaryForward<Add>, BinaryBackward<Add>);
  add(Op::kAdd3, NaryForward<false>, NaryBackward<false>);
  add(Op::kAdd4, NaryForward<false>, NaryBackward<false>);
  add(Op::kMul2, BinaryForward<Mul>, BinaryBackward<Mul>);
  add(Op::kMul3, NaryForward<true>, NaryBackward<true>);
  add(Op::kSub, BinaryForward<Sub>, BinaryBackward<Sub>);
  add(Op::kDiv, BinaryForward<Div>, BinaryBackward<Div>);
  add(Op::kActionDist, ActionDistForward, ActionDistBackward);
  add(Op::kQValue, QValueForward, QValueBackward);
  add(Op::kStopGradient, UnaryForward<Identity>, StopGradientBackward);
  add(Op::kSample, SampleForward, SampleBackward);
  add(Op::kLogProb, LogProbForward, LogProbBackward);
  add(Op::kMeanLast, ReduceForward<Reduce::kMean, false>, ReduceBackward<Reduce::kMean, false>);
  add(Op::kSumLast, ReduceForward<Reduce::kSum, false>, ReduceBackward<Reduce::kSum, false>);
  add(Op::kStdLast, ReduceForward<Reduce::kStd, false>, ReduceBackward<Reduce::kStd, false>);
  add(Op::kMeanAll, ReduceForward<Reduce::kMean, true>, ReduceBackward<Reduce::kMean, true>);
  add(Op::kSumAll, ReduceForward<Reduce::kSum, true>, ReduceBackward<Reduce::kSum, true>);
  add(Op::kStdAll, ReduceForward<Reduce::kStd, true>, ReduceBackward<Reduce::kStd, true>);
  add(Op::kCumsum, CumsumForward, CumsumBackward);
  add(Op::kDiscountedCumsum, DiscountedCumsumForward, DiscountedCumsumBackward);
  add(Op::kSquaredDiff, BinaryForward<SquaredDiff>, BinaryBackward<SquaredDiff>);
  add(Op::kNeg, UnaryForward<Scale<-1, 1>>, UnaryBackward<Scale<-1, 1>>);
  add(Op::kScale0p1, UnaryForward<Scale<1, 10>>, UnaryBackward<Scale<1, 10>>);
  add(Op::kScale0p01, UnaryForward<Scale<1, 100>>, UnaryBackward<Scale<1, 100>>);
  add(Op::kScale0p5, UnaryForward<Scale<1, 2>>, UnaryBackward<Scale<1, 2>>);
  add(Op::kScale2, UnaryForward<Scale<2, 1>>, UnaryBackward<Scale<2, 1>>);
  add(Op::kMinLast, ReduceForward<Reduce::kMin, false>, ReduceBackward<Reduce::kMin, false>);
  add(Op::kMaxLast, ReduceForward<Reduce::kMax, false>, ReduceBackward<Reduce::kMax, false>);
  add(Op::kMin2, BinaryForward<Min2>, BinaryBackward<Min2>);
  add(Op::kMax2, BinaryForward<Max2>, BinaryBackward<Max2>);
  add(Op::kClamp, UnaryForward<Clamp>, UnaryBackward<Clamp>);
  add(Op::kAbs, UnaryForward<Abs>, UnaryBackward<Abs>);
  add(Op::kSquare, UnaryForward<Square>, UnaryBackward<Square>);
  add(Op::kLog, UnaryForward<Log>, UnaryBackward<Log>);
  add(Op::kExp, UnaryForward<Exp>, UnaryBackward<Exp>);
  add(Op::kSin, UnaryForward<Sin>, UnaryBackward<Sin>);
  add(Op::kCos, UnaryForward<Cos>, UnaryBackward<Cos>);
  add(Op::kTan, UnaryForward<Tan>, UnaryBackward<Tan>);
  add(Op::kAtan, UnaryForward<Atan>, UnaryBackward<Atan>);
  add(Op::kTanh, UnaryForward<Tanh>, UnaryBackward<Tanh>);
  add(Op::kPolicyLoss, OutputForward, OutputBackward);
  add(Op::kCriticLoss, OutputForward, OutputBackward);
  k.push_back({Op::kDone, nullptr, nullptr});  // an input: LossProgram loads it
  add(Op::kQValues, DiscreteOnly, DiscreteOnly);
  add(Op::kLogProbs, DiscreteOnly, DiscreteOnly);
  add(Op::kProbs, DiscreteOnly, DiscreteOnly);
  for (Op input : {Op::kValueNet, Op::kLogProbOld, Op::kValueOld, Op::kAdvantage, Op::kReturn,
                   Op::kClipEpsilon}) {
    k.push_back({input, nullptr, nullptr});  // inputs: LossProgram loads them
  }
  add(Op::kStateValue, StateValueForward, StateValueBackward);
  add(Op::kClipRatio, BinaryForward<ClipRatio>, BinaryBackward<ClipRatio>);
  add(Op::kClipEpsilonRange, BinaryForward<ClipEpsilon>, BinaryBackward<ClipEpsilon>);
  return k;
}

const std::vector<OpKernel>& Kernels() {
  static const std::vector<OpKernel> kernels = [] {
    std::vector<OpKernel> rows = BuildKernels();
    METAPG_CHECK(rows.size() == static_cast<size_t>(Op::kCount)) << "kernel table size";
    for (size_t i = 0; i < rows.size(); ++i) {
      METAPG_CHECK(static_cast<size_t>(rows[i].op) == i)
          << "kernel table order at " << Info(rows[i].op).name;
    }
    return rows;
  }();
  return kernels;
}

}  // namespace

const OpKernel& Kernel(Op op) { return Kernels()[static_cast<size_t>(op)]; }

const OpKernel& Kernel(Op op, ActionSpace space) {
  if (space == ActionSpace::kDiscrete) {
    if (const OpKernel* discrete = DiscreteKernel(op)) return *discrete;
  }
  return Kernel(op);
}

const OpKernel& Kernel(Op op, ActionSpace space, PolicyHead head) {
  if (space == ActionSpace::kContinuous && head == PolicyHead::kGaussian) {
    if (const OpKernel* gaussian = GaussianKernel(op)) return *gaussian;
  }
  return Kernel(op, space);
}

int RowsOf(Shape shape, const Dims& dims) { return shape == Shape::kScalar ? 1 : dims.batch; }

int ColsOf(Shape shape, const Dims& dims) {
  switch (shape) {
    case Shape::kBatchAction:
    case Shape::kBatchActions:  // discrete: dims.action is the number of actions
      return dims.action;
    case Shape::kBatchState:
      return dims.obs;
    default:
      return 1;
  }
}

}  // namespace metapg
