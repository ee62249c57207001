#include "metapg/tensor/matrix.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

namespace metapg {
namespace {

bool IsAligned(const float* p) { return reinterpret_cast<uintptr_t>(p) % Matrix::kAlignment == 0; }

TEST(MatrixTest, ConstructsZeroedAndAligned) {
  Matrix m(3, 5);
  EXPECT_EQ(m.rows(), 3);
  EXPECT_EQ(m.cols(), 5);
  EXPECT_EQ(m.size(), 15u);
  EXPECT_TRUE(IsAligned(m.data()));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 5; ++c) EXPECT_EQ(m.at(r, c), 0.0f);
  }
}

TEST(MatrixTest, DefaultIsEmpty) {
  Matrix m;
  EXPECT_EQ(m.rows(), 0);
  EXPECT_EQ(m.cols(), 0);
  EXPECT_EQ(m.size(), 0u);
}

TEST(MatrixTest, AtIsRowMajor) {
  Matrix m(2, 3);
  m.at(1, 2) = 7.0f;
  m.at(0, 1) = 3.0f;
  EXPECT_EQ(m.data()[1 * 3 + 2], 7.0f);
  EXPECT_EQ(m.data()[1], 3.0f);
}

TEST(MatrixTest, ResizeReallocatesOnlyToGrow) {
  Matrix m(4, 8);
  const float* before = m.data();
  m.Resize(2, 8);
  EXPECT_EQ(m.data(), before);
  EXPECT_EQ(m.rows(), 2);
  EXPECT_EQ(m.size(), 16u);
  m.Resize(8, 4);
  EXPECT_EQ(m.data(), before);
  m.Resize(16, 16);
  EXPECT_GE(m.capacity(), 256u);
  EXPECT_TRUE(IsAligned(m.data()));
  m.SetZero();
  for (size_t i = 0; i < m.size(); ++i) EXPECT_EQ(m.data()[i], 0.0f);
}

TEST(MatrixTest, CopyIsDeepAndMoveTransfers) {
  Matrix a(2, 2);
  a.at(0, 0) = 1.0f;
  a.at(1, 1) = 4.0f;
  Matrix b = a;
  b.at(0, 0) = 9.0f;
  EXPECT_EQ(a.at(0, 0), 1.0f);
  EXPECT_EQ(b.at(1, 1), 4.0f);
  EXPECT_NE(a.data(), b.data());

  Matrix c(5, 5);
  c = a;
  EXPECT_EQ(c.rows(), 2);
  EXPECT_EQ(c.at(1, 1), 4.0f);

  const float* storage = a.data();
  Matrix d = std::move(a);
  EXPECT_EQ(d.data(), storage);
  EXPECT_EQ(d.at(1, 1), 4.0f);
  Matrix e;
  e = std::move(d);
  EXPECT_EQ(e.data(), storage);
  EXPECT_EQ(e.rows(), 2);
}

}  // namespace
}  // namespace metapg
