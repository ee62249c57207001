#include "metapg/tensor/thin_product.h"

#include <dnnl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/tensor/gemm.h"
#include "metapg/tensor/matrix_engine_for_test.h"
#include "metapg/tensor/product_engine.h"

namespace metapg {
namespace {

using testing_util::ReducedPrecisionForTest;

struct Shape {
  int m, n, k;
};

// The thin products of a SAC update at the paper's sizes (Cartpole: batch 64, obs 5, action 1;
// Walker: batch 128, obs 24, action 6), with the transposes they run with.
struct UpdateShape {
  int m, n, k;
  bool ta, tb;
  float beta;
};
constexpr UpdateShape kUpdateShapes[] = {
    {64, 256, 5, false, false, 0}, {64, 2, 256, false, false, 0}, {64, 256, 6, false, false, 0},
    {64, 1, 256, false, false, 0}, {64, 256, 1, false, true, 0},  {64, 6, 256, false, true, 1},
    {256, 2, 64, true, false, 0},  {64, 256, 2, false, true, 0},  {5, 256, 64, true, false, 0},
    {256, 1, 64, true, false, 0},  {6, 256, 64, true, false, 0},  {128, 1, 256, false, false, 0},
    {128, 256, 1, false, true, 0}, {256, 1, 128, true, false, 0},
};

// Odd sizes besides: vector tails (not multiples of 16), k = 1, one-row and one-column products.
constexpr Shape kOddShapes[] = {{1, 1, 1},    {7, 33, 17},  {65, 7, 1}, {17, 3, 31}, {33, 17, 7},
                                {3, 40, 100}, {100, 5, 3},  {13, 7, 9}, {7, 300, 7}, {250, 6, 33},
                                {1, 17, 300}, {300, 1, 19}, {8, 8, 1},  {9, 1, 8},   {2, 129, 16}};

struct Operands {
  bool ta, tb;
  int m, n, k, lda, ldb, ldc;
  std::vector<float> a, b, c;
};

// Row strides wider than the rows (lda, ldb, ldc), so a kernel assuming dense rows fails.
Operands MakeOperands(bool ta, bool tb, int m, int n, int k, Rng& rng) {
  Operands o{ta, tb, m, n, k, (ta ? m : k) + 3, (tb ? k : n) + 5, n + 2, {}, {}, {}};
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

std::vector<float> Sgemm(const Operands& o, float alpha, float beta) {
  std::vector<float> c = o.c;
  EXPECT_EQ(dnnl_sgemm(o.ta ? 'T' : 'N', o.tb ? 'T' : 'N', o.m, o.n, o.k, alpha, o.a.data(), o.lda,
                       o.b.data(), o.ldb, beta, c.data(), o.ldc),
            dnnl_success);
  return c;
}

// Returns C after ThinProduct, or nothing when it declined (then C must be untouched).
std::vector<float> Thin(const Operands& o, float alpha, float beta, bool* ran) {
  std::vector<float> c = o.c;
  *ran = ThinProduct(o.ta, o.tb, o.m, o.n, o.k, alpha, o.a.data(), o.lda, o.b.data(), o.ldb, beta,
                     c.data(), o.ldc);
  if (!*ran) {
    EXPECT_EQ(c, o.c) << "declined, yet wrote C";
  }
  return c;
}

bool HasAvx512() { return __builtin_cpu_supports("avx512f"); }

// Both sums are float32 over k + 1 terms, each within (k + 1)·u of Σ|terms| (u = 2^-24) of
// the exact value, so they differ by at most twice that.
void ExpectCloseToSgemm(const Operands& o, float alpha, float beta, const std::vector<float>& got,
                        const std::vector<float>& want, const std::string& what) {
  const double u = std::ldexp(1.0, -24);
  int reported = 0;
  for (int i = 0; i < o.m; ++i) {
    for (int j = 0; j < o.ldc; ++j) {
      const size_t at = static_cast<size_t>(i) * o.ldc + j;
      if (j >= o.n) {
        ASSERT_EQ(got[at], o.c[at]) << what << ": wrote C's padding at " << i << "," << j;
        continue;
      }
      double scale = std::abs(beta * o.c[at]);
      for (int p = 0; p < o.k; ++p) scale += std::abs(static_cast<double>(A(o, i, p)) * B(o, p, j));
      scale *= std::abs(alpha) > 1.0f ? std::abs(alpha) : 1.0f;
      const double bound = 2.0 * (o.k + 2) * u * scale + 1e-30;
      if (std::abs(static_cast<double>(got[at]) - want[at]) > bound && reported++ < 5) {
        ADD_FAILURE() << what << " at " << i << "," << j << ": " << got[at] << " vs sgemm "
                      << want[at] << " (bound " << bound << ")";
      }
    }
  }
}

std::string Describe(const Operands& o, float alpha, float beta) {
  return std::to_string(o.m) + "x" + std::to_string(o.n) + "x" + std::to_string(o.k) +
         " tA=" + std::to_string(o.ta) + " tB=" + std::to_string(o.tb) +
         " alpha=" + std::to_string(alpha) + " beta=" + std::to_string(beta);
}

TEST(ThinProductTest, CoversTheUpdatesThinProductsAndDeclinesTheRest) {
  if (!HasAvx512()) {
    for (const UpdateShape& s : kUpdateShapes) {
      EXPECT_FALSE(ThinProductCovers(s.ta, s.tb, s.m, s.n, s.k, s.beta));
    }
    GTEST_SKIP() << "no AVX-512F: every product stays on dnnl_sgemm";
  }
  for (const UpdateShape& s : kUpdateShapes) {
    EXPECT_TRUE(ThinProductCovers(s.ta, s.tb, s.m, s.n, s.k, s.beta))
        << s.m << "x" << s.n << "x" << s.k << " tA=" << s.ta << " tB=" << s.tb;
  }
  EXPECT_FALSE(ThinProductCovers(false, false, 64, 256, 256, 0.0f));  // not thin
  EXPECT_FALSE(ThinProductCovers(false, false, 8, 8, 8, 0.0f));
  EXPECT_FALSE(ThinProductCovers(false, false, 64, 256, 5, 0.5f));  // beta other than 0, 1
  EXPECT_FALSE(ThinProductCovers(true, true, 6, 256, 64, 0.0f));    // m thin, B transposed
  EXPECT_TRUE(ThinProductCovers(true, false, 6, 256, 64, 1.0f));
}

class ThinProductMatchesSgemm : public ::testing::TestWithParam<std::tuple<bool, bool, float>> {};

TEST_P(ThinProductMatchesSgemm, OnTheUpdatesShapesAndOddOnes) {
  if (!HasAvx512()) GTEST_SKIP() << "no AVX-512F";
  const auto [ta, tb, beta] = GetParam();
  std::vector<Shape> shapes(std::begin(kOddShapes), std::end(kOddShapes));
  for (const UpdateShape& s : kUpdateShapes) shapes.push_back({s.m, s.n, s.k});
  Rng rng(3);
  int ran_count = 0;
  for (const Shape& s : shapes) {
    const Operands o = MakeOperands(ta, tb, s.m, s.n, s.k, rng);
    for (float alpha : {1.0f, -0.75f}) {
      bool ran = false;
      const std::vector<float> got = Thin(o, alpha, beta, &ran);
      EXPECT_EQ(ran, ThinProductCovers(ta, tb, s.m, s.n, s.k, beta));
      if (!ran) continue;
      ++ran_count;
      ExpectCloseToSgemm(o, alpha, beta, got, Sgemm(o, alpha, beta), Describe(o, alpha, beta));
    }
  }
  // every shape is thin; only m-thin products with a transposed B and k >= 8 decline.
  EXPECT_GE(ran_count, 2 * (static_cast<int>(shapes.size()) - (tb ? 6 : 0)));
}

INSTANTIATE_TEST_SUITE_P(TransposesAndBeta, ThinProductMatchesSgemm,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool(),
                                            ::testing::Values(0.0f, 1.0f)));

// Dense rows (ld = cols, as the networks call them): the kernels use B in place where its rows
// are dense and 64-byte aligned, and copy it otherwise; both, with B at an aligned address and
// one float past it.
TEST(ThinProductTest, MatchesSgemmWithDenseOperandsInPlaceOrCopied) {
  if (!HasAvx512()) GTEST_SKIP() << "no AVX-512F";
  Rng rng(6);
  for (const UpdateShape& s : kUpdateShapes) {
    for (int shift : {0, 1}) {
      Operands o = MakeOperands(s.ta, s.tb, s.m, s.n, s.k, rng);
      o.lda = s.ta ? s.m : s.k;
      o.ldb = s.tb ? s.k : s.n;
      o.ldc = s.n;
      o.c.resize(static_cast<size_t>(s.m) * o.ldc);
      // B at a 64-byte boundary, or one float past it.
      std::vector<float> storage(o.b.size() + 32);
      float* base = storage.data();
      while (reinterpret_cast<uintptr_t>(base) % 64 != 0) ++base;
      float* b = base + shift;
      std::copy(o.b.begin(), o.b.begin() + static_cast<ptrdiff_t>((s.tb ? s.n : s.k) * o.ldb), b);
      o.b.assign(b, b + (s.tb ? s.n : s.k) * o.ldb);
      std::vector<float> got = o.c, want = o.c;
      ASSERT_TRUE(ThinProduct(o.ta, o.tb, o.m, o.n, o.k, 1.0f, o.a.data(), o.lda, b, o.ldb, s.beta,
                              got.data(), o.ldc));
      ASSERT_EQ(dnnl_sgemm(o.ta ? 'T' : 'N', o.tb ? 'T' : 'N', o.m, o.n, o.k, 1.0f, o.a.data(),
                           o.lda, b, o.ldb, s.beta, want.data(), o.ldc),
                dnnl_success);
      ExpectCloseToSgemm(o, 1.0f, s.beta, got, want,
                         Describe(o, 1.0f, s.beta) + " shift " + std::to_string(shift));
    }
  }
}

// A NaN in A fills its row of C, an infinity in B its column (rows with a NaN stay NaN), and a
// NaN in C is dropped when beta is 0: as dnnl_sgemm does, in each kernel.
TEST(ThinProductTest, NanAndInfinityPropagateAsInSgemm) {
  if (!HasAvx512()) GTEST_SKIP() << "no AVX-512F";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // one shape per kernel: k thin (rows), m thin (rows), n thin with A transposed (columns),
  // n thin (dot products).
  const UpdateShape cases[] = {{64, 256, 5, false, false, 0}, {5, 256, 64, true, false, 0},
                               {256, 2, 64, true, false, 1},  {64, 2, 256, false, false, 0},
                               {64, 6, 256, false, true, 1},  {64, 256, 2, false, true, 1}};
  Rng rng(8);
  for (const UpdateShape& s : cases) {
    Operands o = MakeOperands(s.ta, s.tb, s.m, s.n, s.k, rng);
    const int i0 = s.m / 2, p0 = s.k - 1, p1 = 0, j1 = s.n - 1;
    (s.ta ? o.a[p0 * o.lda + i0] : o.a[i0 * o.lda + p0]) = nan;
    (s.tb ? o.b[j1 * o.ldb + p1] : o.b[p1 * o.ldb + j1]) = inf;
    o.c[0] = nan;
    bool ran = false;
    const std::vector<float> got = Thin(o, 1.0f, s.beta, &ran);
    ASSERT_TRUE(ran);
    const std::vector<float> want = Sgemm(o, 1.0f, s.beta);
    int nans = 0, infs = 0;
    for (int i = 0; i < s.m; ++i) {
      for (int j = 0; j < s.n; ++j) {
        const size_t at = static_cast<size_t>(i) * o.ldc + j;
        ASSERT_EQ(std::isnan(got[at]), std::isnan(want[at]))
            << Describe(o, 1, s.beta) << " at " << i << "," << j << ": " << got[at];
        if (std::isinf(want[at])) {
          EXPECT_EQ(got[at], want[at]);
          ++infs;
        }
        nans += std::isnan(got[at]);
      }
    }
    EXPECT_GE(nans, s.n);      // the NaN row at least
    EXPECT_GE(infs, s.m - 2);  // the infinite column, less the NaN rows
    EXPECT_EQ(std::isnan(got[0]), s.beta == 1.0f || i0 == 0);
  }
}

TEST(ThinProductTest, DeclinesEverythingWhileSwitchedOffOnThisThread) {
  if (!HasAvx512()) GTEST_SKIP() << "no AVX-512F";
  Rng rng(4);
  const Operands o = MakeOperands(false, false, 64, 2, 256, rng);
  bool ran = false;
  {
    const ScopedThinProductsOff off;
    { const ScopedThinProductsOff nested; }
    Thin(o, 1.0f, 0.0f, &ran);  // C untouched when it declines (checked inside)
    EXPECT_FALSE(ran) << "after a nested scope ended";
  }
  Thin(o, 1.0f, 0.0f, &ran);
  EXPECT_TRUE(ran);
}

bool BitEqual(const std::vector<float>& x, const std::vector<float>& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) == 0;
}

// Gemm runs the thin kernels only under a reduced-precision engine: with none, or an f32 one,
// it is dnnl_sgemm bit for bit, on shapes where the kernels' sums come out differently.
TEST(ThinProductTest, GemmUsesThemOnlyUnderAReducedPrecisionEngine) {
  Rng rng(21);
  ProductEngine f32(Precision::kF32);
  const ReducedPrecisionForTest available(Precision::kBf16);
  std::optional<ProductEngine> bf16;
  if (available.runs()) bf16.emplace(Precision::kBf16);
  int differ = 0;
  for (const UpdateShape& s : kUpdateShapes) {
    const Operands o = MakeOperands(s.ta, s.tb, s.m, s.n, s.k, rng);
    const std::vector<float> sgemm = Sgemm(o, 1.0f, s.beta);
    auto gemm = [&](ProductEngine* engine) {
      std::vector<float> c = o.c;
      const ScopedProductEngine use(engine);
      Gemm(o.ta, o.tb, o.m, o.n, o.k, 1.0f, o.a.data(), o.lda, o.b.data(), o.ldb, s.beta, c.data(),
           o.ldc);
      return c;
    };
    const std::string what = Describe(o, 1.0f, s.beta);
    EXPECT_TRUE(BitEqual(gemm(nullptr), sgemm)) << what;
    EXPECT_TRUE(BitEqual(gemm(&f32), sgemm)) << what;
    bool ran = false;
    const std::vector<float> thin = Thin(o, 1.0f, s.beta, &ran);
    differ += ran && !BitEqual(thin, sgemm);
    if (bf16) {
      EXPECT_FALSE(bf16->UsesMatrixEngine(s.m, s.n, s.k, 1.0f)) << what;
      EXPECT_TRUE(BitEqual(gemm(&*bf16), ran ? thin : sgemm)) << what;
    }
  }
  if (HasAvx512()) {
    EXPECT_GT(differ, 0) << "no shape tells the kernels' sums from sgemm's";
  }
  if (bf16) {
    EXPECT_EQ(bf16->primitive_count(), 0);
  }
}

}  // namespace
}  // namespace metapg
