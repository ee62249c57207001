#include "metapg/nn/tanh_gaussian_vector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/nn/tanh_gaussian.h"
#include "metapg/tensor/matrix_engine_for_test.h"
#include "metapg/tensor/product_engine.h"

namespace metapg {
namespace {

// A batch of head inputs with every case the head distinguishes: actions inside the clip,
// exactly on it, in both tails, at +-1, and a NaN.
struct HeadInputs {
  int batch = 0, action_dim = 0;
  std::vector<float> net_out, loc, scale, noise, action, d_loc, d_scale, d_log_prob;
};

HeadInputs MakeInputs(int batch, int action_dim, uint64_t seed) {
  HeadInputs h;
  h.batch = batch;
  h.action_dim = action_dim;
  const int n = batch * action_dim;
  Rng rng(seed);
  for (int k = 0; k < 2 * n; ++k) h.net_out.push_back(static_cast<float>(rng.Uniform(-6, 6)));
  for (int k = 0; k < n; ++k) {
    h.loc.push_back(static_cast<float>(rng.Uniform(-2, 2)));
    h.scale.push_back(static_cast<float>(rng.Uniform(0.01, 3)));
    h.noise.push_back(static_cast<float>(rng.Normal()));
    h.action.push_back(static_cast<float>(std::tanh(rng.Uniform(-5, 5))));
    h.d_loc.push_back(static_cast<float>(rng.Uniform(-1, 1)));
    h.d_scale.push_back(static_cast<float>(rng.Uniform(-1, 1)));
  }
  for (int b = 0; b < batch; ++b) h.d_log_prob.push_back(static_cast<float>(rng.Uniform(-1, 1)));
  const float specials[] = {kLogProbClip, -kLogProbClip, 1.0f, -1.0f, 0.9995f, -0.99999f, 0.0f};
  for (size_t j = 0; j < std::size(specials) && j < h.action.size(); ++j) {
    h.action[3 * j % n] = specials[j];
  }
  return h;
}

struct HeadOutputs {
  std::vector<float> loc, scale, d_net_out, sample, log_prob, d_loc, d_scale, d_action;
};

HeadOutputs RunHead(const HeadInputs& h) {
  const int n = h.batch * h.action_dim;
  HeadOutputs o;
  o.loc.resize(n);
  o.scale.resize(n);
  PolicyHeadForward(h.net_out.data(), h.batch, h.action_dim, o.loc.data(), o.scale.data());
  o.d_net_out.assign(2 * n, 0.5f);
  PolicyHeadBackward(h.net_out.data(), h.d_loc.data(), h.d_scale.data(), h.batch, h.action_dim,
                     o.d_net_out.data());
  o.sample.resize(n);
  TanhGaussianSample(h.loc.data(), h.scale.data(), h.noise.data(), n, o.sample.data());
  o.log_prob.resize(h.batch);
  TanhGaussianLogProb(h.loc.data(), h.scale.data(), h.action.data(), h.batch, h.action_dim,
                      o.log_prob.data());
  o.d_loc.assign(n, 0.25f);
  o.d_scale.assign(n, -0.25f);
  o.d_action.assign(n, 0.0f);
  TanhGaussianLogProbBackward(h.loc.data(), h.scale.data(), h.action.data(), h.d_log_prob.data(),
                              h.batch, h.action_dim, o.d_loc.data(), o.d_scale.data(),
                              o.d_action.data());
  return o;
}

std::vector<std::vector<float> HeadOutputs::*> Fields() {
  return {&HeadOutputs::loc,     &HeadOutputs::scale,    &HeadOutputs::d_net_out,
          &HeadOutputs::sample,  &HeadOutputs::log_prob, &HeadOutputs::d_loc,
          &HeadOutputs::d_scale, &HeadOutputs::d_action};
}

bool BitEqual(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Inside a reduced-precision update the head's float vector forms agree with the double path
// to float accuracy, on every case, including the tails the caller computes in double.
TEST(TanhGaussianVectorTest, AgreesWithTheDoublePathInsideReducedPrecisionUpdates) {
  testing_util::ReducedPrecisionForTest allow(Precision::kBf16);
  if (!allow.runs()) GTEST_SKIP() << "no bf16 matmul in oneDNN here";
  for (const auto& [batch, action_dim] : {std::pair{64, 1}, std::pair{128, 6}, std::pair{7, 3}}) {
    SCOPED_TRACE(std::to_string(batch) + "x" + std::to_string(action_dim));
    const HeadInputs h = MakeInputs(batch, action_dim, 11 + batch);
    const HeadOutputs want = RunHead(h);
    ProductEngine engine(Precision::kBf16);
    ScopedProductEngine scope(&engine);
    ASSERT_TRUE(ReducedPrecisionInstalled());
    const HeadOutputs got = RunHead(h);
    bool any_differs = false;
    for (auto field : Fields()) {
      const std::vector<float>& w = want.*field;
      const std::vector<float>& g = got.*field;
      ASSERT_EQ(w.size(), g.size());
      for (size_t k = 0; k < w.size(); ++k) {
        if (std::isnan(w[k])) {
          EXPECT_TRUE(std::isnan(g[k])) << k;
          continue;
        }
        // a few float ulps of the largest terms (log_prob sums terms of size ~10)
        EXPECT_NEAR(g[k], w[k], 2e-5 * (1.0 + std::fabs(w[k]))) << "element " << k;
      }
      any_differs = any_differs || !BitEqual(w, g);
    }
    // the vector forms did run (they round differently from the double path somewhere)
    if (vector_head::Available()) {
      EXPECT_TRUE(any_differs);
    }
  }
}

// In f32 (no engine, or an f32 one) the head is the double path, bit for bit.
TEST(TanhGaussianVectorTest, F32UpdatesKeepTheDoublePathBitForBit) {
  const HeadInputs h = MakeInputs(128, 6, 5);
  const HeadOutputs want = RunHead(h);
  ProductEngine engine(Precision::kF32);
  ScopedProductEngine scope(&engine);
  EXPECT_FALSE(ReducedPrecisionInstalled());
  const HeadOutputs got = RunHead(h);
  for (auto field : Fields()) EXPECT_TRUE(BitEqual(want.*field, got.*field));
}

TEST(TanhGaussianVectorTest, NonFiniteInputsStayNonFinite) {
  if (!vector_head::Available()) GTEST_SKIP() << "no AVX-512F here";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float x[4] = {nan, inf, -inf, 0.0f};
  float out[4];
  vector_head::SoftplusPlus(x, 4, 0.0f, out);
  EXPECT_TRUE(std::isnan(out[0]));
  EXPECT_EQ(out[1], inf);
  EXPECT_EQ(out[2], 0.0f);
  EXPECT_NEAR(out[3], std::log(2.0f), 1e-6f);
  vector_head::Sigmoid(x, 4, out);
  EXPECT_TRUE(std::isnan(out[0]));
  EXPECT_EQ(out[1], 1.0f);
  EXPECT_EQ(out[2], 0.0f);
  EXPECT_EQ(out[3], 0.5f);
}

}  // namespace
}  // namespace metapg
