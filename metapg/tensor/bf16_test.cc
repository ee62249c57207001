#include "metapg/tensor/bf16.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "metapg/core/rng.h"

namespace metapg {
namespace {

float FromBits(uint32_t bits) {
  float x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

TEST(Bf16Test, RoundsToNearestEven) {
  EXPECT_EQ(RoundToBf16(1.0f), 0x3f80);
  EXPECT_EQ(RoundToBf16(-2.0f), 0xc000);
  // 1 + 2^-8 is halfway between 1 and 1 + 2^-7: ties go to the even neighbour, 1.
  EXPECT_EQ(RoundToBf16(1.0f + std::ldexp(1.0f, -8)), 0x3f80);
  // 1 + 3·2^-8 is halfway between 1 + 2^-7 (odd) and 1 + 2^-6: up.
  EXPECT_EQ(RoundToBf16(1.0f + 3 * std::ldexp(1.0f, -8)), 0x3f82);
  // just above the halfway point rounds up.
  EXPECT_EQ(RoundToBf16(FromBits(0x3f808001u)), 0x3f81);
  EXPECT_EQ(Bf16ToFloat(0x3f81), 1.0f + std::ldexp(1.0f, -7));
}

TEST(Bf16Test, SpecialValuesAsTheCpuConvertsThem) {
  EXPECT_EQ(RoundToBf16(std::numeric_limits<float>::infinity()), 0x7f80);
  EXPECT_TRUE(std::isnan(Bf16ToFloat(RoundToBf16(std::numeric_limits<float>::quiet_NaN()))));
  // a signalling NaN whose payload sits in the low bits must not round to infinity.
  EXPECT_TRUE(std::isnan(Bf16ToFloat(RoundToBf16(FromBits(0x7f800001u)))));
  // denormals count as zero (vcvtneps2bf16), keeping the sign.
  EXPECT_EQ(RoundToBf16(FromBits(0x00000fffu)), 0x0000);
  EXPECT_EQ(RoundToBf16(FromBits(0x80400000u)), 0x8000);
  // the largest float rounds up to infinity.
  EXPECT_EQ(RoundToBf16(std::numeric_limits<float>::max()), 0x7f80);
}

TEST(Bf16Test, VectorPathGivesTheScalarBits) {
  // Random bit patterns (every exponent, NaNs and denormals included), in a block with a row
  // stride and a column count that leaves a partial vector.
  Rng rng(7);
  const int rows = 5, cols = 37, ld = 41;
  std::vector<float> src(rows * ld);
  for (float& x : src) x = FromBits(static_cast<uint32_t>(rng.NextU64()));
  std::vector<Bf16> hi(rows * cols), hi_copy(rows * cols), lo(rows * cols);
  ToBf16Parts(src.data(), rows, cols, ld, {hi.data(), hi_copy.data(), lo.data(), cols});
  for (int r = 0; r < rows; ++r) {
    for (int j = 0; j < cols; ++j) {
      const float x = src[r * ld + j];
      const Bf16 want_hi = RoundToBf16(x);
      ASSERT_EQ(hi[r * cols + j], want_hi) << "x bits " << std::hex << std::bit_cast<uint32_t>(x);
      ASSERT_EQ(hi_copy[r * cols + j], want_hi);
      const Bf16 want_lo = RoundToBf16(x - Bf16ToFloat(want_hi));
      const bool both_nan =
          std::isnan(Bf16ToFloat(lo[r * cols + j])) && std::isnan(Bf16ToFloat(want_lo));
      if (!both_nan) {
        ASSERT_EQ(lo[r * cols + j], want_lo);
      }
    }
  }
}

// The high part alone takes its own vector path (32 lanes a conversion): the same bits, over
// rows whose widths leave every kind of tail.
TEST(Bf16Test, TheHighPartAloneGivesTheScalarBits) {
  Rng rng(8);
  for (const int cols : {1, 15, 16, 17, 31, 32, 33, 48, 77, 256}) {
    const int rows = 3, ld = cols + 5;
    std::vector<float> src(rows * ld);
    for (float& x : src) x = FromBits(static_cast<uint32_t>(rng.NextU64()));
    std::vector<Bf16> hi(rows * cols + 1, 0x1234);  // one guard entry past the block
    ToBf16Parts(src.data(), rows, cols, ld, {hi.data(), nullptr, nullptr, cols});
    for (int r = 0; r < rows; ++r) {
      for (int j = 0; j < cols; ++j) {
        ASSERT_EQ(hi[r * cols + j], RoundToBf16(src[r * ld + j])) << "cols " << cols << " " << j;
      }
    }
    EXPECT_EQ(hi.back(), 0x1234) << "cols " << cols;
    std::vector<Bf16> flat(cols);
    ToBf16(src.data(), cols, flat.data());
    EXPECT_EQ(std::vector<Bf16>(hi.begin(), hi.begin() + cols), flat);
  }
}

TEST(Bf16Test, HighAndLowPartsKeepSixteenBits) {
  // x = hi + lo + r with |r| <= 2^-8 |x - hi| <= 2^-16 |x| (two roundings at unit roundoff
  // 2^-8), for normal floats whose low part stays normal.
  Rng rng(3);
  std::vector<float> x(4096);
  for (float& v : x)
    v = static_cast<float>(rng.Uniform(-1.0, 1.0) * std::exp(rng.Uniform(-20, 20)));
  std::vector<Bf16> hi(x.size()), lo(x.size());
  ToBf16Parts(x.data(), 1, static_cast<int>(x.size()), 0, {hi.data(), nullptr, lo.data(), 0});
  double worst_two = 0.0, worst_one = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double two = Bf16ToFloat(hi[i]) + static_cast<double>(Bf16ToFloat(lo[i]));
    worst_two = std::max(worst_two, std::abs(two - x[i]) / std::abs(x[i]));
    worst_one = std::max(worst_one,
                         std::abs(Bf16ToFloat(hi[i]) - static_cast<double>(x[i])) / std::abs(x[i]));
  }
  EXPECT_LE(worst_one, std::ldexp(1.0, -8));
  EXPECT_LE(worst_two, std::ldexp(1.0, -16));
  EXPECT_GT(worst_one, 64 * worst_two);  // the low part does add eight bits
}

}  // namespace
}  // namespace metapg
