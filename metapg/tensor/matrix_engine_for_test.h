#pragma once

// Test-only: whether this process can run the reduced precisions. Where oneDNN has no AMX
// kernel they refuse to start; a test that needs them then checks that refusal instead (and
// skips its numbers with GTEST_SKIP, saying so).

#include <gtest/gtest.h>

#include "metapg/core/error.h"
#include "metapg/tensor/precision.h"
#include "metapg/tensor/product_engine.h"

namespace metapg::testing_util {

inline bool MatrixEngineOrRefusal(Precision precision) {
  if (PrecisionUnsupportedReason(precision).empty()) return true;
  EXPECT_THROW(ProductEngine engine(precision), InputError);
  return false;
}

}  // namespace metapg::testing_util
