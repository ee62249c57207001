// A bf16 learner's updates with the tanh-Gaussian head's vector forms (nn/tanh_gaussian_vector.h)
// against the same updates with the scalar head.

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/graph/warm_start.h"
#include "metapg/nn/tanh_gaussian_vector.h"
#include "metapg/rl/learner.h"
#include "metapg/rl/minibatches_for_test.h"
#include "metapg/tensor/gemm.h"
#include "metapg/tensor/matrix_engine_for_test.h"

namespace metapg {
namespace {

// Walker's observation and action sizes and batch, small networks.
constexpr int kObs = 24, kAction = 6, kBatch = 128;

struct Batches : testing_util::MinibatchesForTest {
  Batches(int count, uint64_t seed) : MinibatchesForTest(count, kBatch, kObs, kAction, seed) {}
};

constexpr Network kNetworks[] = {Network::kPolicy, Network::kQ1, Network::kQ2, Network::kQTarget1,
                                 Network::kQTarget2};

// 200 updates of the SAC warm start in bf16, the head vector or scalar; the parameters of all
// five networks after them, and how many head calls took the vector forms.
std::vector<std::vector<float>> Train(bool scalar_head, int64_t* vector_calls) {
  const Batches batches(6, 3);
  Rng rng(11);
  LearnerOptions o;
  o.batch = kBatch;
  o.agent.hidden = {32, 32};
  o.precision = Precision::kBf16;
  Learner learner(WarmStart("sac", 60, 4), kObs, kAction, o, rng);
  StreamNoise noise(12);
  UseOneThreadInThisThread();
  const int64_t before = vector_head::VectorCallsOnThisThread();
  for (int i = 0; i < 200; ++i) {
    const size_t k = i % batches.s.size();
    std::optional<vector_head::ScopedScalarHead> scalar;
    if (scalar_head) scalar.emplace();
    const UpdateResult r = learner.Update(batches.s[k].data(), batches.a[k].data(),
                                          batches.r[k].data(), batches.s1[k].data(), noise);
    EXPECT_FALSE(r.diverged) << i;
  }
  *vector_calls = vector_head::VectorCallsOnThisThread() - before;
  std::vector<std::vector<float>> params;
  for (Network n : kNetworks) {
    const std::span<const float> p = learner.agent().parameters(n);
    params.emplace_back(p.begin(), p.end());
  }
  return params;
}

// Bit for bit: the vector forms round to the scalar path's floats on every element these
// updates meet, so the two runs never part.
TEST(LearnerVectorHeadTest, Bf16UpdatesWithTheVectorHeadEqualTheScalarHeadsBitForBit) {
  if (!vector_head::Available()) GTEST_SKIP() << "no AVX-512F here: the head is scalar";
  const testing_util::ReducedPrecisionForTest allow(Precision::kBf16);
  if (!allow.runs()) GTEST_SKIP() << "no bf16 matmul in oneDNN here";
  int64_t vector_calls = 0, scalar_run_vector_calls = 0;
  const auto vector = Train(/*scalar_head=*/false, &vector_calls);
  const auto scalar = Train(/*scalar_head=*/true, &scalar_run_vector_calls);
  EXPECT_GT(vector_calls, 0);  // the vector forms did run
  EXPECT_EQ(scalar_run_vector_calls, 0);
  ASSERT_EQ(vector.size(), scalar.size());
  for (size_t i = 0; i < vector.size(); ++i) {
    EXPECT_EQ(vector[i], scalar[i]) << "network " << i;
  }
}

}  // namespace
}  // namespace metapg
