// cumsum and discounted_cumsum over a batch of trajectories in time order
// (LossBatch::segment_ends, the rollout trainer's rollout.trajectory_minibatches): the scans
// restart after every segment's last row, forward and backward; without segment ends they run
// over the whole batch as before.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/loss/loss_program.h"

namespace metapg {
namespace {

// Eight rows: three segments, rows 0-2, 3-5 and 6-7 (an episode ended at rows 2 and 5; row 7
// is the stream's last).
const std::vector<float> kEnds = {0, 0, 1, 0, 0, 1, 0, 1};
const std::vector<float> kRewards = {1, 2, 3, 4, 5, 6, 7, 8};
constexpr float kGamma = 0.5f;

struct ScanBatch {
  Dims dims{8, 3, 2};
  Mlp policy{{3, {8}, 4}};
  Mlp critic{{5, {8}, 1}};
  std::vector<float> p, q, gp, g1, g2, s, a, w;
  ScanBatch() {
    Rng rng(9);
    p.resize(policy.parameter_count());
    q.resize(critic.parameter_count());
    policy.Initialize(p.data(), rng);
    critic.Initialize(q.data(), rng);
    gp.resize(p.size());
    g1.resize(q.size());
    g2.resize(q.size());
    for (int i = 0; i < 24; ++i) s.push_back(static_cast<float>(rng.Uniform(-1, 1)));
    for (int i = 0; i < 16; ++i) a.push_back(static_cast<float>(rng.Uniform(-0.8, 0.8)));
    w.assign(8, 0.0f);
  }
  LossValues Run(LossProgram& program, const float* ends) {
    StreamNoise noise(1);
    LossBatch b{s.data(), s.data(), a.data(), kRewards.data(), kGamma};
    b.returns = w.data();
    b.segment_ends = ends;
    return program.Run(b, {p.data(), q.data(), q.data(), q.data(), q.data()}, noise,
                       {gp.data(), g1.data(), g2.data()});
  }
};

// L_Q = mean(discounted_cumsum(r, γ) + cumsum(r)); L_π = mean(discounted_cumsum(lp, γ)·r) +
// mean(cumsum(lp)·r) with lp = log π(a|s), whose gradient runs back through both scans.
Graph ScanGraph() {
  Graph g = Graph::WithInputs({.on_policy = true});
  const int r = static_cast<int>(Op::kReward), gamma = static_cast<int>(Op::kDiscount);
  const int dist =
      g.Add(Op::kActionDist, {static_cast<int>(Op::kPolicy), static_cast<int>(Op::kState)});
  const int lp = g.Add(Op::kLogProb, {dist, static_cast<int>(Op::kAction)});
  const int a =
      g.Add(Op::kMeanAll, {g.Add(Op::kMul2, {g.Add(Op::kDiscountedCumsum, {lp, gamma}), r})});
  const int b = g.Add(Op::kMeanAll, {g.Add(Op::kMul2, {g.Add(Op::kCumsum, {lp}), r})});
  const int returns = g.Add(Op::kDiscountedCumsum, {r, gamma});
  const int sums = g.Add(Op::kCumsum, {r});
  g.AddOutputs(g.Add(Op::kAdd2, {a, b}), g.Add(Op::kMeanAll, {g.Add(Op::kAdd2, {returns, sums})}));
  return g;
}

// L_π = mean(lp·ret_t): with ret_t the scans' adjoint weights, its gradient is ScanGraph's.
Graph WeightedLogProbGraph() {
  Graph g = Graph::WithInputs({.on_policy = true});
  const int dist =
      g.Add(Op::kActionDist, {static_cast<int>(Op::kPolicy), static_cast<int>(Op::kState)});
  const int lp = g.Add(Op::kLogProb, {dist, static_cast<int>(Op::kAction)});
  const int ret = g.input_index(Op::kReturn);
  const int r = static_cast<int>(Op::kReward);
  g.AddOutputs(g.Add(Op::kMeanAll, {g.Add(Op::kMul2, {lp, ret})}), g.Add(Op::kMeanAll, {r}));
  return g;
}

// The value of the canonical graph's node `op` applied to r_t.
std::vector<float> ScanOfRewards(const LossProgram& program, Op op) {
  const Graph& g = program.graph();
  for (int i = 0; i < g.size(); ++i) {
    if (g.node(i).op == op && g.node(i).inputs[0] == static_cast<int>(Op::kReward)) {
      const Matrix& m = program.value(i).data;
      return {m.data(), m.data() + m.size()};
    }
  }
  ADD_FAILURE() << "no scan of r_t";
  return {};
}

TEST(TrajectoryScanTest, ScansRestartAtSegmentEndsAndRunOverTheBatchWithout) {
  ScanBatch f;
  LossProgram program(ScanGraph(), f.policy, f.critic, f.dims);
  f.Run(program, kEnds.data());
  // by hand, γ = 0.5: 3, 2 + 1.5, 1 + 1.75 | 6, 5 + 3, 4 + 4 | 8, 7 + 4
  EXPECT_EQ(ScanOfRewards(program, Op::kDiscountedCumsum),
            (std::vector<float>{2.75f, 3.5f, 3, 8, 8, 6, 11, 8}));
  EXPECT_EQ(ScanOfRewards(program, Op::kCumsum), (std::vector<float>{1, 3, 6, 4, 9, 15, 7, 15}));
  f.Run(program, nullptr);  // rows in no order: one scan over the batch
  EXPECT_EQ(ScanOfRewards(program, Op::kCumsum), (std::vector<float>{1, 3, 6, 10, 15, 21, 28, 36}));
  EXPECT_FLOAT_EQ(ScanOfRewards(program, Op::kDiscountedCumsum)[5], 6 + 0.5f * (7 + 0.5f * 8));
}

TEST(TrajectoryScanTest, GradientsFlowBackOnlyWithinASegment) {
  ScanBatch f;
  LossProgram scans(ScanGraph(), f.policy, f.critic, f.dims);
  f.Run(scans, kEnds.data());
  const std::vector<float> through_scans = f.gp;
  // ∂L_π/∂lp_k = (Σ_{j≤k in k's segment} γ^(k−j) r_j + Σ_{j≥k in it} r_j) / 8
  const int start[] = {0, 0, 0, 3, 3, 3, 6, 6}, end[] = {2, 2, 2, 5, 5, 5, 7, 7};
  for (int k = 0; k < 8; ++k) {
    double weight = 0.0;
    for (int j = start[k]; j <= k; ++j) weight += std::pow(kGamma, k - j) * kRewards[j];
    for (int j = k; j <= end[k]; ++j) weight += kRewards[j];
    f.w[k] = static_cast<float>(weight);
  }
  LossProgram weighted(WeightedLogProbGraph(), f.policy, f.critic, f.dims);
  f.Run(weighted, nullptr);
  double norm = 0.0;
  for (size_t i = 0; i < f.gp.size(); ++i) {
    EXPECT_NEAR(through_scans[i], f.gp[i], 1e-5 * (1 + std::abs(f.gp[i]))) << i;
    norm += double{f.gp[i]} * f.gp[i];
  }
  EXPECT_GT(norm, 0.0);
  // and the same scans without segment ends give another gradient
  f.Run(scans, nullptr);
  EXPECT_NE(f.gp, through_scans);
}

}  // namespace
}  // namespace metapg
