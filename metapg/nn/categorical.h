#pragma once

// The policy head for n discrete actions: the policy network outputs n logits per row and the
// distribution is Categorical(softmax(logits)). Every function works on row-major
// [batch, n] arrays in double per element and allocates nothing; every d_* output is
// ACCUMULATED (+=).

namespace metapg {

// log_probs = logits − logsumexp(logits), per row, with the row's maximum subtracted first so
// that no exp overflows (the stable log-softmax).
void CategoricalLogSoftmax(const float* logits, int batch, int n, float* log_probs);

// Given d_log_probs, accumulates d_logits: d_logit_j = g_j − π_j·Σ_k g_k.
void CategoricalLogSoftmaxBackward(const float* log_probs, const float* d_log_probs, int batch,
                                   int n, float* d_logits);

// π = exp(log_probs), n·batch elements.
void CategoricalProbs(const float* log_probs, int count, float* probs);

// One index per row from a uniform u in [0, 1) supplied by the caller: the smallest j with
// π_0 + … + π_j > u·Σ_k π_k (normalizing by the row's sum keeps float rounding from running
// past the last action). The index is written as a float, as the action buffer holds it.
void CategoricalSample(const float* log_probs, const float* uniform, int batch, int n,
                       float* index);

// The most probable action per row (the first on ties), as a float index.
void CategoricalMode(const float* scores, int batch, int n, float* index);

// Entropy −Σ_j π_j log π_j per row -> entropy [batch].
void CategoricalEntropy(const float* log_probs, int batch, int n, float* entropy);

// Φ(x), the standard normal CDF: maps an N(0, 1) draw to a uniform in (0, 1), so that the
// interpreter's noise sources serve categorical samples too.
float UniformFromNormal(float x);

}  // namespace metapg
