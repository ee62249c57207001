#pragma once

// Test-only: the reduced precisions, on every machine. Where oneDNN has an AMX kernel they run
// as users run them. Where it has none, users are refused at start: a ReducedPrecisionForTest
// checks that refusal, then lets the precision run on oneDNN's other bf16 kernels while it
// lives (the same bf16 operands and float32 accumulation, only slower), so that the numbers
// are checked there too rather than skipped.

#include <gtest/gtest.h>

#include <optional>

#include "metapg/core/error.h"
#include "metapg/tensor/precision.h"
#include "metapg/tensor/product_engine.h"

namespace metapg::testing_util {

class ReducedPrecisionForTest {
 public:
  explicit ReducedPrecisionForTest(Precision precision) {
    if (PrecisionUnsupportedReason(precision).empty()) return;
    EXPECT_THROW(ProductEngine engine(precision), InputError);
    allow_.emplace();
    runs_ = PrecisionUnsupportedReason(precision).empty();
  }

  // False only where oneDNN has no bf16 matmul at all (a test then skips, saying so).
  bool runs() const { return runs_; }

 private:
  std::optional<ScopedBf16OnAnyKernelForTesting> allow_;
  bool runs_ = true;
};

}  // namespace metapg::testing_util
