#pragma once

// Double AVX-512 forms of the tanh-Gaussian head's element-wise math (tanh_gaussian.h), 8 lanes
// at a time on glibc's libmvec (exp, log, log1p, tanh, atanh: a few double ulps from libm, part
// of libc6). Reduced-precision updates take them: there the scalar libm calls were ~10% of a
// Walker-sized bf16 update (perf, AMD Zen 5). They evaluate the scalar path's expressions in
// the same order and without FMA contraction, so that after rounding to float the results
// almost always equal the scalar path's (an earlier float form, commit 0aec90d, cost
// paper-budget learning). Elements in log_prob's clipped tails are only flagged: the caller
// computes them in scalar double. Contiguous arrays of n elements; nothing allocates.

#include <cstdint>

namespace metapg::vector_head {

// Whether the CPU runs these (AVX-512F).
bool Available();

// out = float(softplus(x) + add), softplus as the scalar head: max(x, 0) + log1p(exp(-|x|)).
void SoftplusPlus(const float* x, int n, float add, float* out);
// out = sigmoid(x) in double, as the scalar head: 1 / (1 + exp(-x)) for x >= 0, else
// exp(x) / (1 + exp(x)).
void Sigmoid(const float* x, int n, double* out);
// action = float(tanh(loc + scale * noise)), in double.
void Sample(const float* loc, const float* scale, const float* noise, int n, float* action);

// For each element inside the clip (not |action| >= kLogProbClip; NaN counts as inside):
// term = its log-density (the Normal log-density of atanh(action) minus tanh's
// log-det-Jacobian) and in_tail = 0; otherwise in_tail = 1 and term is unspecified.
void InsideLogProb(const float* loc, const float* scale, const float* action, int n, double* term,
                   uint8_t* in_tail);

// For each element inside the clip: the log-density's derivatives by loc, scale and action;
// in_tail as above.
void InsideLogProbGradients(const float* loc, const float* scale, const float* action, int n,
                            double* g_loc, double* g_scale, double* g_action, uint8_t* in_tail);

// Benchmarks and tests: while one lives, the calling thread's head takes the scalar path in
// every precision (the baseline that the vector forms are measured and checked against).
class ScopedScalarHead {
 public:
  ScopedScalarHead();
  ~ScopedScalarHead();
  ScopedScalarHead(const ScopedScalarHead&) = delete;
  ScopedScalarHead& operator=(const ScopedScalarHead&) = delete;
};
// False while a ScopedScalarHead lives on this thread.
bool EnabledOnThisThread();

// How many head calls took the vector forms on this thread (tests: that a path ran).
int64_t VectorCallsOnThisThread();
void CountVectorCall();

}  // namespace metapg::vector_head
