#include "metapg/tensor/gemm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "metapg/core/rng.h"

namespace metapg {
namespace {

// Reference row-major product in double.
void NaiveGemm(bool ta, bool tb, int m, int n, int k, float alpha, const std::vector<float>& a,
               int lda, const std::vector<float>& b, int ldb, float beta, std::vector<float>& c,
               int ldc) {
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      double sum = 0.0;
      for (int p = 0; p < k; ++p) {
        const double av = ta ? a[p * lda + i] : a[i * lda + p];
        const double bv = tb ? b[j * ldb + p] : b[p * ldb + j];
        sum += av * bv;
      }
      c[i * ldc + j] = static_cast<float>(alpha * sum + beta * c[i * ldc + j]);
    }
  }
}

std::vector<float> RandomVector(size_t n, Rng& rng) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
  return v;
}

struct GemmCase {
  bool ta;
  bool tb;
};

class GemmTest : public ::testing::TestWithParam<GemmCase> {};

TEST_P(GemmTest, MatchesNaiveLoopWithStridesAlphaBeta) {
  const auto [ta, tb] = GetParam();
  Rng rng(17);
  const int m = 13, n = 29, k = 37;
  // Padded leading dimensions, so a kernel that assumes dense rows fails.
  const int lda = (ta ? m : k) + 3;
  const int ldb = (tb ? k : n) + 5;
  const int ldc = n + 2;
  const int a_rows = ta ? k : m;
  const int b_rows = tb ? n : k;
  const std::vector<float> a = RandomVector(static_cast<size_t>(a_rows) * lda, rng);
  const std::vector<float> b = RandomVector(static_cast<size_t>(b_rows) * ldb, rng);
  const std::vector<float> c0 = RandomVector(static_cast<size_t>(m) * ldc, rng);
  for (const auto& [alpha, beta] : {std::pair{1.0f, 0.0f}, {1.0f, 1.0f}, {-0.7f, 0.3f}}) {
    std::vector<float> expected = c0;
    std::vector<float> actual = c0;
    NaiveGemm(ta, tb, m, n, k, alpha, a, lda, b, ldb, beta, expected, ldc);
    Gemm(ta, tb, m, n, k, alpha, a.data(), lda, b.data(), ldb, beta, actual.data(), ldc);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < ldc; ++j) {
        const size_t idx = static_cast<size_t>(i) * ldc + j;
        if (j >= n) {
          // padding columns of C must not be touched.
          EXPECT_EQ(actual[idx], c0[idx]) << "padding at " << i << "," << j;
        } else {
          EXPECT_NEAR(actual[idx], expected[idx], 1e-5f * (1.0f + std::abs(expected[idx])))
              << "ta=" << ta << " tb=" << tb << " alpha=" << alpha << " beta=" << beta << " at "
              << i << "," << j;
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllTransposes, GemmTest,
                         ::testing::Values(GemmCase{false, false}, GemmCase{false, true},
                                           GemmCase{true, false}, GemmCase{true, true}));

TEST(GemmTest, BetaZeroIgnoresGarbageInC) {
  Rng rng(3);
  const int m = 4, n = 6, k = 5;
  const std::vector<float> a = RandomVector(m * k, rng);
  const std::vector<float> b = RandomVector(k * n, rng);
  std::vector<float> c(m * n, std::numeric_limits<float>::quiet_NaN());
  std::vector<float> expected(m * n, 0.0f);
  NaiveGemm(false, false, m, n, k, 1.0f, a, k, b, n, 0.0f, expected, n);
  Gemm(false, false, m, n, k, 1.0f, a.data(), k, b.data(), n, 0.0f, c.data(), n);
  for (int i = 0; i < m * n; ++i) EXPECT_NEAR(c[i], expected[i], 1e-5f);
}

TEST(GemmTest, EmptyInnerDimensionOnlyScalesC) {
  std::vector<float> c = {1.0f, 2.0f, 3.0f, 4.0f};
  Gemm(false, false, 2, 2, 0, 1.0f, nullptr, 1, nullptr, 2, 0.5f, c.data(), 2);
  EXPECT_EQ(c, (std::vector<float>{0.5f, 1.0f, 1.5f, 2.0f}));
}

TEST(GemmTest, RecorderKeepsTheShapesOfCallsWhileAlive) {
  std::vector<float> a(12, 1.0f), b(12, 1.0f), c(16, 0.0f);
  Gemm(false, false, 2, 2, 2, 1.0f, a.data(), 2, b.data(), 2, 0.0f, c.data(), 2);  // not recorded
  std::vector<GemmCall> calls;
  {
    GemmRecorder recorder;
    Gemm(true, false, 3, 4, 2, 1.0f, a.data(), 3, b.data(), 4, 1.0f, c.data(), 4);
    Gemm(false, true, 2, 3, 4, 1.0f, a.data(), 4, b.data(), 4, 0.0f, c.data(), 3);
    calls = recorder.calls();
  }
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_TRUE(calls[0].transpose_a);
  EXPECT_FALSE(calls[0].transpose_b);
  EXPECT_EQ(calls[0].m, 3);
  EXPECT_EQ(calls[0].n, 4);
  EXPECT_EQ(calls[0].k, 2);
  EXPECT_EQ(calls[0].beta, 1.0f);
  EXPECT_TRUE(calls[1].transpose_b);
  EXPECT_EQ(calls[1].ldc, 3);
  GemmRecorder again;  // the first one is gone, so this one may start
  EXPECT_TRUE(again.calls().empty());
}

TEST(GemmTest, WorksAfterUseOneThreadInThisThread) {
  UseOneThreadInThisThread();
  Rng rng(5);
  const int m = 64, n = 256, k = 256;
  const std::vector<float> a = RandomVector(m * k, rng);
  const std::vector<float> b = RandomVector(k * n, rng);
  std::vector<float> expected(m * n, 0.0f), actual(m * n, 0.0f);
  NaiveGemm(false, false, m, n, k, 1.0f, a, k, b, n, 0.0f, expected, n);
  Gemm(false, false, m, n, k, 1.0f, a.data(), k, b.data(), n, 0.0f, actual.data(), n);
  for (int i = 0; i < m * n; ++i) {
    EXPECT_NEAR(actual[i], expected[i], 1e-5f * (1.0f + std::abs(expected[i])));
  }
}

}  // namespace
}  // namespace metapg
