#include "metapg/nn/tanh_gaussian_vector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/nn/tanh_gaussian.h"
#include "metapg/tensor/matrix_engine_for_test.h"
#include "metapg/tensor/product_engine.h"

namespace metapg {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Head inputs drawn from several regimes per element: ordinary values, large and tiny ones,
// actions on and within a few ulps of the clip, at and beyond +-1, and NaN / inf (what a
// diverging evolved loss feeds the head).
struct HeadInputs {
  int batch = 0, action_dim = 0;
  std::vector<float> net_out, loc, scale, noise, action, d_loc, d_scale, d_log_prob;
};

float Pick(Rng& rng, std::initializer_list<float> specials) {
  const auto* p = specials.begin();
  return p[static_cast<size_t>(rng.Uniform(0, static_cast<double>(specials.size()))) %
           specials.size()];
}

float RawValue(Rng& rng) {
  const double r = rng.Uniform(0, 1);
  if (r < 0.6) return static_cast<float>(rng.Uniform(-6, 6));
  if (r < 0.8) return static_cast<float>(rng.Uniform(-100, 100));
  if (r < 0.9) return static_cast<float>(rng.Uniform(-1e-6, 1e-6));
  return Pick(rng, {kNan, kInf, -kInf, 1e30f, -1e30f, 0.0f, -0.0f, 40.0f, -40.0f, 745.0f});
}

float Loc(Rng& rng) {
  const double r = rng.Uniform(0, 1);
  if (r < 0.7) return static_cast<float>(rng.Uniform(-3, 3));
  if (r < 0.85) return static_cast<float>(rng.Uniform(-60, 60));
  if (r < 0.95) return static_cast<float>(rng.Uniform(-1e-20, 1e-20));
  return Pick(rng, {kNan, kInf, -kInf, 1e30f, -1e30f, -0.0f});
}

float Scale(Rng& rng) {
  const double r = rng.Uniform(0, 1);
  if (r < 0.6) return static_cast<float>(rng.Uniform(1e-3, 3));
  if (r < 0.8) return static_cast<float>(std::exp(rng.Uniform(-15, 15)));
  if (r < 0.95) return static_cast<float>(rng.Uniform(1e-3, 1.1e-3));
  return Pick(rng, {kNan, kInf, 0.0f, -1.0f, 1e-30f, 1e30f});
}

float Action(Rng& rng) {
  const double r = rng.Uniform(0, 1);
  const float sign = rng.Uniform(0, 1) < 0.5 ? -1.0f : 1.0f;
  if (r < 0.5) return static_cast<float>(std::tanh(rng.Uniform(-5, 5)));
  if (r < 0.7) return sign * static_cast<float>(rng.Uniform(0.998, 0.99999));
  if (r < 0.85) {
    // within 4 float ulps of the clip, on both sides
    float a = kLogProbClip;
    const int steps = static_cast<int>(rng.Uniform(-4, 5));
    for (int i = 0; i < std::abs(steps); ++i) a = std::nextafter(a, steps < 0 ? 0.0f : 2.0f);
    return sign * a;
  }
  if (r < 0.95) return static_cast<float>(rng.Uniform(-1e-4, 1e-4));
  return Pick(rng, {kNan, kInf, -kInf, 1.0f, -1.0f, 1.5f, 0.0f, -0.0f});
}

float Noise(Rng& rng) {
  const double r = rng.Uniform(0, 1);
  if (r < 0.9) return static_cast<float>(rng.Normal());
  if (r < 0.97) return static_cast<float>(rng.Uniform(-1e3, 1e3));
  return Pick(rng, {kNan, kInf, -kInf, 0.0f});
}

HeadInputs MakeInputs(int batch, int action_dim, uint64_t seed) {
  HeadInputs h;
  h.batch = batch;
  h.action_dim = action_dim;
  const int n = batch * action_dim;
  Rng rng(seed);
  for (int k = 0; k < 2 * n; ++k) h.net_out.push_back(RawValue(rng));
  for (int k = 0; k < n; ++k) {
    h.loc.push_back(Loc(rng));
    h.scale.push_back(Scale(rng));
    h.noise.push_back(Noise(rng));
    h.action.push_back(Action(rng));
    h.d_loc.push_back(static_cast<float>(rng.Uniform(-1, 1)));
    h.d_scale.push_back(static_cast<float>(rng.Uniform(-1, 1)));
  }
  for (int b = 0; b < batch; ++b) h.d_log_prob.push_back(static_cast<float>(rng.Uniform(-1, 1)));
  return h;
}

struct HeadOutputs {
  std::vector<float> loc, scale, d_net_out, sample, log_prob, d_loc, d_scale, d_action;
};

// Every head function the update calls, on the inputs (the accumulating outputs start from
// nonzero values).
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
  o.d_action.assign(n, 0.125f);
  TanhGaussianLogProbBackward(h.loc.data(), h.scale.data(), h.action.data(), h.d_log_prob.data(),
                              h.batch, h.action_dim, o.d_loc.data(), o.d_scale.data(),
                              o.d_action.data());
  return o;
}

// The five head calls that have vector forms (the sample's backward has no libm call).
constexpr int kVectorCallsPerRun = 5;

struct Field {
  const char* name;
  std::vector<float> HeadOutputs::*member;
};

const Field kFields[] = {
    {"loc", &HeadOutputs::loc},
    {"scale", &HeadOutputs::scale},
    {"d_net_out", &HeadOutputs::d_net_out},
    {"sample", &HeadOutputs::sample},
    {"log_prob", &HeadOutputs::log_prob},
    {"d_loc", &HeadOutputs::d_loc},
    {"d_scale", &HeadOutputs::d_scale},
    {"d_action", &HeadOutputs::d_action},
};

// Distance in float ulps (0 for two NaNs; a NaN against a number is as far as it gets).
int64_t UlpDistance(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) {
    return std::isnan(a) && std::isnan(b) ? 0 : std::numeric_limits<int64_t>::max();
  }
  auto ordered = [](float x) {
    int32_t i;
    std::memcpy(&i, &x, sizeof i);
    return i < 0 ? -static_cast<int64_t>(i & 0x7fffffff) : static_cast<int64_t>(i);
  };
  const int64_t d = ordered(a) - ordered(b);
  return d < 0 ? -d : d;
}

bool BitEqual(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// The shapes: Cartpole's and Walker's action sizes, and ones whose element counts leave every
// remainder of the 8-lane vectors and of the 256-element chunks.
constexpr std::pair<int, int> kShapes[] = {{4096, 1}, {2048, 6}, {331, 7}, {97, 3}, {5, 1}};

// Inside a reduced-precision update the vector forms give the scalar path's floats bit for
// bit, NaNs' bits included, on ~160k outputs across every regime above. (libmvec's doubles
// differ from libm's in a third of the cases, by up to 3 ulps; rounding to float hides that
// except with odds of ~1e-8 a value, so a difference here means a change in what is computed.)
// The largest difference in float ulps is reported.
TEST(TanhGaussianVectorTest, MatchesTheScalarHeadBitForBitOnRandomAndEdgeInputs) {
  if (!vector_head::Available()) GTEST_SKIP() << "no AVX-512F here: the head is scalar";
  testing_util::ReducedPrecisionForTest allow(Precision::kBf16);
  if (!allow.runs()) GTEST_SKIP() << "no bf16 matmul in oneDNN here";
  int64_t worst[std::size(kFields)] = {};
  int64_t differing_bits[std::size(kFields)] = {};
  int64_t compared = 0, non_finite = 0;
  for (const auto& [batch, action_dim] : kShapes) {
    SCOPED_TRACE(std::to_string(batch) + "x" + std::to_string(action_dim));
    const HeadInputs h = MakeInputs(batch, action_dim, 101 + batch * action_dim);
    const HeadOutputs want = RunHead(h);
    ProductEngine engine(Precision::kBf16);
    const ScopedProductEngine scope(&engine);
    ASSERT_TRUE(ReducedPrecisionInstalled());
    const int64_t calls = vector_head::VectorCallsOnThisThread();
    const HeadOutputs got = RunHead(h);
    EXPECT_EQ(vector_head::VectorCallsOnThisThread() - calls, kVectorCallsPerRun);
    for (size_t f = 0; f < std::size(kFields); ++f) {
      const std::vector<float>& w = want.*kFields[f].member;
      const std::vector<float>& g = got.*kFields[f].member;
      ASSERT_EQ(w.size(), g.size());
      compared += static_cast<int64_t>(w.size());
      for (size_t k = 0; k < w.size(); ++k) {
        non_finite += !std::isfinite(w[k]);
        worst[f] = std::max(worst[f], UlpDistance(w[k], g[k]));
        if (std::memcmp(&w[k], &g[k], sizeof(float)) != 0) {
          ++differing_bits[f];
          ADD_FAILURE() << kFields[f].name << " element " << k << ": scalar " << w[k] << ", vector "
                        << g[k];
        }
      }
    }
  }
  for (size_t f = 0; f < std::size(kFields); ++f) {
    std::printf("%-9s largest difference %lld float ulp, %lld elements' bits differ\n",
                kFields[f].name, static_cast<long long>(worst[f]),
                static_cast<long long>(differing_bits[f]));
    RecordProperty(std::string(kFields[f].name) + "_max_ulp", std::to_string(worst[f]));
  }
  std::printf("%lld outputs compared, %lld of them NaN or inf\n", static_cast<long long>(compared),
              static_cast<long long>(non_finite));
  EXPECT_GT(non_finite, 0);  // the NaN / inf regimes reached the outputs
}

// f32 updates, and reduced-precision ones under a ScopedScalarHead, take the scalar path:
// no vector call is made and every output is bit for bit the no-engine head's.
TEST(TanhGaussianVectorTest, F32AndTheScalarScopeKeepTheScalarPathBitForBit) {
  const HeadInputs h = MakeInputs(512, 6, 5);
  const HeadOutputs want = RunHead(h);
  {
    ProductEngine engine(Precision::kF32);
    const ScopedProductEngine scope(&engine);
    EXPECT_FALSE(ReducedPrecisionInstalled());
    const int64_t calls = vector_head::VectorCallsOnThisThread();
    const HeadOutputs got = RunHead(h);
    EXPECT_EQ(vector_head::VectorCallsOnThisThread(), calls);
    for (const Field& f : kFields) EXPECT_TRUE(BitEqual(want.*f.member, got.*f.member)) << f.name;
  }
  testing_util::ReducedPrecisionForTest allow(Precision::kBf16);
  if (!allow.runs()) return;
  ProductEngine engine(Precision::kBf16);
  const ScopedProductEngine scope(&engine);
  const vector_head::ScopedScalarHead scalar;
  const int64_t calls = vector_head::VectorCallsOnThisThread();
  const HeadOutputs got = RunHead(h);
  EXPECT_EQ(vector_head::VectorCallsOnThisThread(), calls);
  for (const Field& f : kFields) EXPECT_TRUE(BitEqual(want.*f.member, got.*f.member)) << f.name;
}

// What a NaN-spewing loss hands the vector forms comes back non-finite, lane by lane, and the
// finite lanes beside it are unaffected.
TEST(TanhGaussianVectorTest, NonFiniteInputsGiveNonFiniteOutputsLaneByLane) {
  if (!vector_head::Available()) GTEST_SKIP() << "no AVX-512F here";
  const float x[5] = {kNan, kInf, -kInf, 0.0f, 1e30f};
  float out[5];
  vector_head::SoftplusPlus(x, 5, 0.0f, out);
  EXPECT_TRUE(std::isnan(out[0]));
  EXPECT_EQ(out[1], kInf);
  EXPECT_EQ(out[2], 0.0f);
  EXPECT_FLOAT_EQ(out[3], std::log(2.0f));
  EXPECT_EQ(out[4], 1e30f);
  double sig[5];
  vector_head::Sigmoid(x, 5, sig);
  EXPECT_TRUE(std::isnan(sig[0]));
  EXPECT_EQ(sig[1], 1.0);
  EXPECT_EQ(sig[2], 0.0);
  EXPECT_EQ(sig[3], 0.5);
  const float loc[5] = {kNan, 0.0f, 0.0f, 0.5f, kInf};
  const float scale[5] = {1.0f, kNan, kInf, 1.0f, 1.0f};
  const float noise[5] = {0.0f, 1.0f, 1.0f, kNan, 0.0f};
  float action[5];
  vector_head::Sample(loc, scale, noise, 5, action);
  EXPECT_TRUE(std::isnan(action[0]));
  EXPECT_TRUE(std::isnan(action[1]));
  EXPECT_EQ(action[2], 1.0f);  // tanh(inf)
  EXPECT_TRUE(std::isnan(action[3]));
  EXPECT_EQ(action[4], 1.0f);
  const float a[5] = {0.5f, 0.5f, kNan, 0.9995f, 0.25f};
  double term[5];
  uint8_t tail[5];
  vector_head::InsideLogProb(loc, scale, a, 5, term, tail);
  EXPECT_TRUE(std::isnan(term[0]));
  EXPECT_TRUE(std::isnan(term[1]));
  EXPECT_TRUE(std::isnan(term[2]));
  EXPECT_EQ(tail[2], 0);  // NaN stays inside, as in the scalar path
  EXPECT_EQ(tail[3], 1);
  EXPECT_FALSE(std::isfinite(term[4]));
  double g_loc[5], g_scale[5], g_action[5];
  vector_head::InsideLogProbGradients(loc, scale, a, 5, g_loc, g_scale, g_action, tail);
  EXPECT_TRUE(std::isnan(g_loc[0]));
  EXPECT_TRUE(std::isnan(g_scale[1]));
  EXPECT_TRUE(std::isnan(g_action[2]));
  EXPECT_EQ(tail[3], 1);
  EXPECT_FALSE(std::isfinite(g_loc[4]));
}

}  // namespace
}  // namespace metapg
