#pragma once

// The policy head as ACME's NormalTanhDistribution (acme/jax/networks/distributional.py):
// Independent(TanhTransformed(Normal(loc, scale))) with scale = softplus(raw) + min_scale and
// log_prob clipped at +-0.999 with the average tail masses beyond. The policy network is one
// Mlp with output_dim = 2 * action_dim: columns [0, A) are loc, [A, 2A) the raw scale
// (equivalent to ACME's two Linear layers on the torso).
//
// All arrays are row-major [batch, action_dim] unless noted; every d_* output is ACCUMULATED
// (+=). Per-element work is done in double and allocates nothing; inside a reduced-precision
// update its libm calls run 8 at a time (tanh_gaussian_vector.h), to the same floats.

namespace metapg {

// scale = softplus(raw) + kMinScale (ACME's min_scale).
inline constexpr float kMinScale = 1e-3f;
// Events are clipped to +-kLogProbClip in log_prob (ACME's threshold).
inline constexpr float kLogProbClip = 0.999f;

// Splits a policy output [batch, 2A] into loc and scale [batch, A].
void PolicyHeadForward(const float* net_out, int batch, int action_dim, float* loc, float* scale);

// d_loc, d_scale [batch, A] -> d_net_out [batch, 2A] (+=). Either of d_loc/d_scale may be
// nullptr (treated as zero).
void PolicyHeadBackward(const float* net_out, const float* d_loc, const float* d_scale, int batch,
                        int action_dim, float* d_net_out);

// Reparameterized sample of n elements: action = tanh(loc + scale * noise), noise ~ N(0, 1)
// supplied by the caller.
void TanhGaussianSample(const float* loc, const float* scale, const float* noise, int n,
                        float* action);

// Given d_action, accumulates d_loc and d_scale from the sampled action and its noise. Either
// of d_loc/d_scale may be nullptr.
void TanhGaussianSampleBackward(const float* action, const float* noise, const float* d_action,
                                int n, float* d_loc, float* d_scale);

// log pi(action | loc, scale) summed over the action dims -> log_prob [batch].
// Inside |a| < 0.999: the Normal log-density of u = atanh(a) minus TFP's tanh log-det-Jacobian
// 2 (log 2 - u - softplus(-2u)). At a <= -0.999: log Phi((-atanh(.999) - loc) / scale) -
// log(0.001); at a >= 0.999: log(1 - Phi((atanh(.999) - loc) / scale)) - log(0.001) (the
// average density of the tail mass; finite for |a| >= 1 too).
void TanhGaussianLogProb(const float* loc, const float* scale, const float* action, int batch,
                         int action_dim, float* log_prob);

// Gradients of TanhGaussianLogProb w.r.t. loc, scale and action given d_log_prob [batch]. The
// action gradient is 0 in the clipped tails. Any of d_loc/d_scale/d_action may be nullptr.
void TanhGaussianLogProbBackward(const float* loc, const float* scale, const float* action,
                                 const float* d_log_prob, int batch, int action_dim, float* d_loc,
                                 float* d_scale, float* d_action);

// Deterministic evaluation action tanh(loc) (ACME's mode()).
void TanhGaussianMode(const float* loc, int n, float* action);

}  // namespace metapg
