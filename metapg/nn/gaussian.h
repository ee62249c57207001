#pragma once

// The policy head of CleanRL's ppo_continuous_action.py (FACTS §10.D): Normal(mean, exp(log_std))
// per action dimension, independent, with the mean the policy network's output and log_std a
// learned parameter vector [A] shared by every state (initialized to 0, so σ = 1). Not
// squashed: a sample can leave the action bounds; the trainer stores it as drawn (its
// log-probability is of that value) and clips only the copy the environment gets
// (ClipAction). The greedy action is the mean, clipped.
//
// Row-major [batch, action_dim] arrays unless noted; every d_* output is ACCUMULATED (+=).
// Per-element work is done in double and allocates nothing.

namespace metapg {

// loc = net_out [batch, A]; scale[i, j] = exp(log_std[j]).
void GaussianHeadForward(const float* net_out, const float* log_std, int batch, int action_dim,
                         float* loc, float* scale);

// d_loc, d_scale [batch, A] -> d_net_out [batch, A] (+=) and d_log_std [A] (+=, summed over
// the rows: dσ/dlog σ = σ). Either of d_loc/d_scale may be nullptr (zero).
void GaussianHeadBackward(const float* scale, const float* d_loc, const float* d_scale, int batch,
                          int action_dim, float* d_net_out, float* d_log_std);

// action = loc + scale·noise over n elements, noise ~ N(0, 1) from the caller.
void GaussianSample(const float* loc, const float* scale, const float* noise, int n, float* action);

// Given d_action: d_loc += d_action, d_scale += d_action·noise. Either may be nullptr.
void GaussianSampleBackward(const float* noise, const float* d_action, int n, float* d_loc,
                            float* d_scale);

// log N(action | loc, scale) summed over the action dims -> log_prob [batch].
void GaussianLogProb(const float* loc, const float* scale, const float* action, int batch,
                     int action_dim, float* log_prob);

// Gradients of GaussianLogProb given d_log_prob [batch]; any output may be nullptr.
void GaussianLogProbBackward(const float* loc, const float* scale, const float* action,
                             const float* d_log_prob, int batch, int action_dim, float* d_loc,
                             float* d_scale, float* d_action);

// The exact entropy Σ_j (log σ_j + ½ log 2πe) of one row (every row has the same σ).
double GaussianEntropy(const float* log_std, int action_dim);

// Clips n actions to the environments' common bounds [-1, 1] (ClipAction).
void ClipToActionBounds(const float* action, int n, float* clipped);

}  // namespace metapg
