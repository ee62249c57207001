#pragma once

// Float AVX-512 forms of the tanh-Gaussian head's element-wise math (tanh_gaussian.h), for
// updates whose products run in a reduced precision: there the head's double libm calls were
// ~10% of a Walker-sized bf16 update (a profile on AMD Zen 5), while the bf16 products round
// far more than float math does. The f32 path never takes these: it stays bit for bit what it
// was. Vector math from glibc's libmvec (a few ulp in float). Elements in log_prob's clipped
// tails are only flagged: the caller computes them in double, as the scalar path does.
// Contiguous arrays of n elements; nothing allocates.

#include <cstdint>

namespace metapg::vector_head {

// Whether the CPU runs these (AVX-512F; every CPU with a native bf16 kernel has it).
bool Available();

// out = softplus(x) + add.
void SoftplusPlus(const float* x, int n, float add, float* out);
// out = sigmoid(x).
void Sigmoid(const float* x, int n, float* out);
// action = tanh(loc + scale * noise).
void Sample(const float* loc, const float* scale, const float* noise, int n, float* action);

// For each element inside the clip (|action| < clip): term = its log-density (the Normal
// log-density of atanh(action) minus tanh's log-det-Jacobian) and in_tail = 0; otherwise
// in_tail = 1 and term is unspecified.
void InsideLogProb(const float* loc, const float* scale, const float* action, int n, float clip,
                   float* term, uint8_t* in_tail);

// For each element inside the clip: the log-density's derivatives by loc, scale and action;
// in_tail as above.
void InsideLogProbGradients(const float* loc, const float* scale, const float* action, int n,
                            float clip, float* g_loc, float* g_scale, float* g_action,
                            uint8_t* in_tail);

// Benchmarks only: while one lives, the calling thread's head takes the double path in every
// precision (update_bench's baseline for measuring these forms in the same process).
class ScopedDoubleHeadForBenchmark {
 public:
  ScopedDoubleHeadForBenchmark();
  ~ScopedDoubleHeadForBenchmark();
  ScopedDoubleHeadForBenchmark(const ScopedDoubleHeadForBenchmark&) = delete;
  ScopedDoubleHeadForBenchmark& operator=(const ScopedDoubleHeadForBenchmark&) = delete;
};
// False while a ScopedDoubleHeadForBenchmark lives on this thread.
bool EnabledOnThisThread();

}  // namespace metapg::vector_head
