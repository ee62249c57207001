#include "metapg/tensor/product_engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "metapg/core/error.h"
#include "metapg/core/rng.h"
#include "metapg/tensor/gemm.h"
#include "metapg/tensor/matrix_engine_for_test.h"
#include "metapg/tensor/thin_product.h"

namespace metapg {
namespace {

using testing_util::ReducedPrecisionForTest;

struct Operands {
  int m, n, k, lda, ldb, ldc;
  bool ta, tb;
  std::vector<float> a, b, c;
};

Operands MakeOperands(bool ta, bool tb, int m, int n, int k, Rng& rng) {
  Operands o{m, n, k, 0, 0, n + 3, ta, tb, {}, {}, {}};
  // row strides wider than the rows, so the engine must honour lda, ldb and ldc.
  o.lda = (ta ? m : k) + 5;
  o.ldb = (tb ? k : n) + 2;
  o.a.resize(static_cast<size_t>(ta ? k : m) * o.lda);
  o.b.resize(static_cast<size_t>(tb ? n : k) * o.ldb);
  o.c.resize(static_cast<size_t>(m) * o.ldc);
  for (float& x : o.a) x = static_cast<float>(rng.Normal());
  for (float& x : o.b) x = static_cast<float>(rng.Normal());
  for (float& x : o.c) x = static_cast<float>(rng.Normal());
  return o;
}

float A(const Operands& o, int i, int p) { return o.ta ? o.a[p * o.lda + i] : o.a[i * o.lda + p]; }
float B(const Operands& o, int p, int j) { return o.tb ? o.b[j * o.ldb + p] : o.b[p * o.ldb + j]; }

// Worst |C − exact| / Σ_p |a_ip||b_pj| over C, for C = op(A) op(B) + beta C0.
double WorstRelativeError(const Operands& o, const std::vector<float>& c0, float beta) {
  double worst = 0.0;
  for (int i = 0; i < o.m; ++i) {
    for (int j = 0; j < o.n; ++j) {
      double exact = beta * c0[i * o.ldc + j], scale = std::abs(beta * c0[i * o.ldc + j]);
      for (int p = 0; p < o.k; ++p) {
        exact += static_cast<double>(A(o, i, p)) * B(o, p, j);
        scale += std::abs(static_cast<double>(A(o, i, p)) * B(o, p, j));
      }
      worst = std::max(worst, std::abs(o.c[i * o.ldc + j] - exact) / scale);
    }
  }
  return worst;
}

double RunAndMeasure(Precision precision, bool ta, bool tb, int m, int n, int k, float beta) {
  Rng rng(11);
  Operands o = MakeOperands(ta, tb, m, n, k, rng);
  const std::vector<float> c0 = o.c;
  ProductEngine engine(precision);
  EXPECT_TRUE(engine.UsesMatrixEngine(m, n, k, 1.0f));
  {
    const ScopedProductEngine use(&engine);
    Gemm(ta, tb, m, n, k, 1.0f, o.a.data(), o.lda, o.b.data(), o.ldb, beta, o.c.data(), o.ldc);
  }
  // the padding between rows of C is not written.
  for (int i = 0; i < m; ++i) {
    for (int j = n; j < o.ldc; ++j) EXPECT_EQ(o.c[i * o.ldc + j], c0[i * o.ldc + j]);
  }
  return WorstRelativeError(o, c0, beta);
}

// Unit roundoffs: bf16 keeps 8 significant bits, float32 24.
const double kBf16Roundoff = std::ldexp(1.0, -8), kF32Roundoff = std::ldexp(1.0, -24);

// bf16: each operand rounded once (relative error u each, 2u + u² per product term), then a
// float32 sum of k + 1 terms (at most (k + 1)·u32 relative to Σ|terms|).
double Bf16Bound(int k) {
  return 2 * kBf16Roundoff + kBf16Roundoff * kBf16Roundoff + (k + 1) * kF32Roundoff;
}
// bf16x3: x = hi + lo + r, |r| <= u²|x|; dropping lo·lo and the two residuals leaves about
// 3u² per term (u² each), plus the float32 sum of 3k + 1 terms.
double Bf16x3Bound(int k) { return 3 * kBf16Roundoff * kBf16Roundoff + (3 * k + 1) * kF32Roundoff; }

class ProductEngineTest : public ::testing::TestWithParam<std::tuple<bool, bool, float>> {};

TEST_P(ProductEngineTest, Bf16WithinItsRoundoffBound) {
  const ReducedPrecisionForTest bf16(Precision::kBf16);
  if (!bf16.runs()) GTEST_SKIP() << "oneDNN has no bf16 matmul here";
  const auto [ta, tb, beta] = GetParam();
  const double err = RunAndMeasure(Precision::kBf16, ta, tb, 48, 40, 64, beta);
  EXPECT_LE(err, Bf16Bound(64));
  // and it really is bf16: far from float32 accuracy.
  EXPECT_GT(err, 100 * 64 * kF32Roundoff);
}

TEST_P(ProductEngineTest, Bf16x3WithinItsRoundoffBound) {
  const ReducedPrecisionForTest bf16x3(Precision::kBf16x3);
  if (!bf16x3.runs()) GTEST_SKIP() << "oneDNN has no bf16 matmul here";
  const auto [ta, tb, beta] = GetParam();
  const double err = RunAndMeasure(Precision::kBf16x3, ta, tb, 48, 40, 64, beta);
  EXPECT_LE(err, Bf16x3Bound(64));
  EXPECT_LT(err, Bf16Bound(64) / 50);  // the low parts do their work
}

INSTANTIATE_TEST_SUITE_P(TransposesAndBeta, ProductEngineTest,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool(),
                                            ::testing::Values(0.0f, 1.0f)));

TEST(ProductEngineScopeTest, ThinProductsStayInF32AndF32StaysBitIdenticalToSgemm) {
  Rng rng(5);
  // thin (k = 6, the first layer) and wide shapes, with and without an engine installed.
  for (const auto& [m, n, k] : {std::tuple{64, 256, 6}, std::tuple{64, 256, 256}}) {
    Operands o = MakeOperands(false, false, m, n, k, rng);
    std::vector<float> plain = o.c, with_f32 = o.c, with_bf16 = o.c;
    Gemm(false, false, m, n, k, 1.0f, o.a.data(), o.lda, o.b.data(), o.ldb, 0.0f, plain.data(),
         o.ldc);
    ProductEngine f32(Precision::kF32);
    {
      const ScopedProductEngine use(&f32);
      Gemm(false, false, m, n, k, 1.0f, o.a.data(), o.lda, o.b.data(), o.ldb, 0.0f, with_f32.data(),
           o.ldc);
    }
    EXPECT_EQ(plain, with_f32);
    if (k >= ProductEngine::kMinDim) continue;
    const ReducedPrecisionForTest available(Precision::kBf16);
    if (!available.runs()) continue;
    ProductEngine bf16(Precision::kBf16);
    EXPECT_FALSE(bf16.UsesMatrixEngine(m, n, k, 1.0f));
    {
      const ScopedProductEngine use(&bf16);
      Gemm(false, false, m, n, k, 1.0f, o.a.data(), o.lda, o.b.data(), o.ldb, 0.0f,
           with_bf16.data(), o.ldc);
    }
    // the thin product stays in float32, on the thin kernels where they run (ThinProduct).
    std::vector<float> thin = o.c;
    if (!ThinProduct(false, false, m, n, k, 1.0f, o.a.data(), o.lda, o.b.data(), o.ldb, 0.0f,
                     thin.data(), o.ldc)) {
      thin = plain;
    }
    EXPECT_EQ(thin, with_bf16);
    EXPECT_EQ(bf16.primitive_count(), 0);
  }
}

TEST(ProductEngineScopeTest, OnePrimitivePerShapeAndScopesRestore) {
  const ReducedPrecisionForTest bf16(Precision::kBf16);
  if (!bf16.runs()) GTEST_SKIP() << "oneDNN has no bf16 matmul here";
  Rng rng(9);
  Operands o = MakeOperands(false, true, 64, 64, 64, rng);
  ProductEngine engine(Precision::kBf16);
  EXPECT_EQ(CurrentProductEngine(), nullptr);
  {
    const ScopedProductEngine use(&engine);
    EXPECT_EQ(CurrentProductEngine(), &engine);
    EXPECT_TRUE(ProductShapesFixed());
    for (int rep = 0; rep < 3; ++rep) {
      Gemm(false, true, 64, 64, 64, 1.0f, o.a.data(), o.lda, o.b.data(), o.ldb, 0.0f, o.c.data(),
           o.ldc);
    }
    EXPECT_EQ(engine.primitive_count(), 1);
    Gemm(false, true, 32, 64, 64, 1.0f, o.a.data(), o.lda, o.b.data(), o.ldb, 1.0f, o.c.data(),
         o.ldc);
    EXPECT_EQ(engine.primitive_count(), 2);
    {
      const ScopedProductEngine none(nullptr);
      EXPECT_EQ(CurrentProductEngine(), nullptr);
      EXPECT_FALSE(ProductShapesFixed());
    }
    EXPECT_EQ(CurrentProductEngine(), &engine);
  }
  EXPECT_EQ(CurrentProductEngine(), nullptr);
}

// A constant second operand (a weight matrix) is converted once per step into the kernel's
// blocked layout and reused; the products equal those of the same operand read as ordinary
// memory, and a new step sees the operand's new values.
TEST(ProductEngineScopeTest, ConstantOperandsConvertOncePerStepAndFollowChanges) {
  for (Precision precision : {Precision::kBf16, Precision::kBf16x3}) {
    const ReducedPrecisionForTest available(precision);
    if (!available.runs()) GTEST_SKIP() << "oneDNN has no bf16 matmul here";
    for (const bool tb : {false, true}) {
      Rng rng(21);
      // B square, so that W and W^T have the same dimensions.
      Operands o = MakeOperands(false, tb, 64, 96, 96, rng);
      ProductEngine plain(precision), cached(precision);
      cached.AddConstantRange(o.b.data(), o.b.size());
      auto product = [&](ProductEngine& engine) {
        std::vector<float> c = o.c;
        Gemm(false, tb, o.m, o.n, o.k, 1.0f, o.a.data(), o.lda, o.b.data(), o.ldb, 0.0f, c.data(),
             o.ldc);
        return c;
      };
      for (int step = 0; step < 3; ++step) {
        std::vector<float> want, got, again;
        {
          const ScopedProductEngine use(&plain);
          want = product(plain);
        }
        {
          const ScopedProductEngine use(&cached);
          got = product(cached);
          again = product(cached);  // the same step: no new conversion
        }
        EXPECT_EQ(got, want) << ToString(precision) << " tb=" << tb << " step " << step;
        EXPECT_EQ(again, want);
        EXPECT_EQ(cached.constant_conversions(), step + 1);
        for (float& x : o.b) x = -0.5f * x + 0.25f;  // the "optimizer step" between steps
      }
      EXPECT_EQ(plain.constant_conversions(), 0);
    }
  }
}

// A constant range whose owner keeps its bf16 copy is read from the copy, unconverted, with
// the converting engine's products bit for bit; an operand stored with ld above its width is
// not dense as the copy's layout needs and is converted as before.
TEST(ProductEngineScopeTest, ConstantOperandsWithAnOwnersCopyAreReadFromIt) {
  const ReducedPrecisionForTest available(Precision::kBf16);
  if (!available.runs()) GTEST_SKIP() << "oneDNN has no bf16 matmul here";
  for (const bool tb : {false, true}) {
    Rng rng(23);
    const Operands o = MakeOperands(false, tb, 64, 96, 80, rng);  // o.b: ld above its width
    const int width = tb ? o.k : o.n;
    std::vector<float> dense;
    for (int r = 0; r < (tb ? o.n : o.k); ++r) {
      dense.insert(dense.end(), o.b.begin() + r * o.ldb, o.b.begin() + r * o.ldb + width);
    }
    for (const bool is_dense : {true, false}) {
      const std::vector<float>& b = is_dense ? dense : o.b;
      const int ldb = is_dense ? width : o.ldb;
      std::vector<Bf16> copy(b.size());
      ToBf16(b.data(), b.size(), copy.data());
      ProductEngine converting(Precision::kBf16), copying(Precision::kBf16);
      converting.AddConstantRange(b.data(), b.size());
      copying.AddConstantRange(b.data(), b.size(), copy.data());
      auto product = [&](ProductEngine& engine) {
        const ScopedProductEngine use(&engine);
        std::vector<float> c = o.c;
        Gemm(false, tb, o.m, o.n, o.k, 1.0f, o.a.data(), o.lda, b.data(), ldb, 0.0f, c.data(),
             o.ldc);
        return c;
      };
      const std::string where = "tb=" + std::to_string(tb) + " dense=" + std::to_string(is_dense);
      EXPECT_EQ(product(copying), product(converting)) << where;
      EXPECT_EQ(copying.copy_reads(), is_dense ? 1 : 0) << where;
      EXPECT_EQ(copying.constant_conversions(), is_dense ? 0 : 1) << where;
      if (is_dense) {
        // the copy is what the engine reads: zeroed, the product is zero.
        for (Bf16& x : copy) x = RoundToBf16(0.0f);
        const std::vector<float> c = product(copying);
        for (int i = 0; i < o.m; ++i) {
          for (int j = 0; j < o.n; ++j) ASSERT_EQ(c[i * o.ldc + j], 0.0f) << where;
        }
      }
    }
  }
}

// The bias and ReLU epilogue gives the bits of the product followed by MlpForward's own pass
// (c + b, then c > 0 ? c : 0): negative sums and NaN become +0, infinities stay; without the ReLU
// only the bias is added. Off the engine, GemmWithBias leaves the bias to the caller.
TEST(ProductEngineScopeTest, TheBiasAndReluEpilogueIsTheSeparatePass) {
  for (Precision precision : {Precision::kBf16, Precision::kBf16x3}) {
    const ReducedPrecisionForTest available(precision);
    if (!available.runs()) continue;
    Rng rng(31);
    const int m = 24, n = 40, k = 16, ldc = n + 3;
    std::vector<float> a(m * k), b(k * n), bias(n);
    for (float& x : a) x = static_cast<float>(rng.Normal());
    for (float& x : b) x = static_cast<float>(rng.Normal());
    for (float& x : bias) x = static_cast<float>(rng.Normal());
    a[3 * k + 2] = std::numeric_limits<float>::quiet_NaN();  // row 3 is NaN throughout
    a[5 * k + 1] = std::numeric_limits<float>::infinity();   // row 5: +-inf or NaN
    for (int j = 0; j < k; ++j) a[7 * k + j] = 0.0f;         // row 7 is the bias alone
    bias[4] = -0.0f;
    bias[6] = std::numeric_limits<float>::infinity();
    ProductEngine engine(precision);
    for (const bool relu : {true, false}) {
      std::vector<float> want(m * ldc, 7.0f), got(m * ldc, 7.0f);
      {
        const ScopedProductEngine use(&engine);
        Gemm(false, false, m, n, k, 1.0f, a.data(), k, b.data(), n, 0.0f, want.data(), ldc);
        EXPECT_TRUE(
            GemmWithBias(m, n, k, a.data(), k, b.data(), n, bias.data(), relu, got.data(), ldc));
      }
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < n; ++j) {
          float& v = want[i * ldc + j];
          v = v + bias[j];
          if (relu) v = v > 0.0f ? v : 0.0f;
        }
      }
      ASSERT_EQ(std::memcmp(got.data(), want.data(), got.size() * sizeof(float)), 0)
          << ToString(precision) << " relu=" << relu;
    }
  }
  std::vector<float> a(8 * 8, 1.0f), b(8 * 8, 1.0f), bias(8, 5.0f), c(8 * 8);
  EXPECT_FALSE(GemmWithBias(8, 8, 8, a.data(), 8, b.data(), 8, bias.data(), true, c.data(), 8));
  EXPECT_EQ(c[0], 8.0f);  // the product alone: f32 adds its bias in its own pass
  const ReducedPrecisionForTest available(Precision::kBf16);
  if (!available.runs()) return;
  ProductEngine engine(Precision::kBf16);
  const ScopedProductEngine use(&engine);
  {
    const ScopedSeparateBiasPass separate;
    EXPECT_FALSE(GemmWithBias(8, 8, 8, a.data(), 8, b.data(), 8, bias.data(), true, c.data(), 8));
    EXPECT_EQ(c[0], 8.0f);
  }
  EXPECT_TRUE(GemmWithBias(8, 8, 8, a.data(), 8, b.data(), 8, bias.data(), true, c.data(), 8));
  EXPECT_EQ(c[0], 13.0f);
}

TEST(PrecisionTest, ParsesItsNamesAndRejectsOthers) {
  for (Precision p : {Precision::kF32, Precision::kBf16x3, Precision::kBf16}) {
    EXPECT_EQ(ParsePrecision(ToString(p)), p);
  }
  try {
    ParsePrecision("fp16");
    FAIL() << "fp16 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("known: f32, bf16x3, bf16"), std::string::npos);
  }
  EXPECT_EQ(PrecisionUnsupportedReason(Precision::kF32), "");
}

}  // namespace
}  // namespace metapg
