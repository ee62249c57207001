#include "metapg/nn/gaussian.h"

#include <algorithm>
#include <cmath>

namespace metapg {
namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;  // ½ log 2π

}  // namespace

void GaussianHeadForward(const float* net_out, const float* log_std, int batch, int action_dim,
                         float* loc, float* scale) {
  std::copy_n(net_out, static_cast<size_t>(batch) * action_dim, loc);
  for (int j = 0; j < action_dim; ++j) {
    const float sigma = static_cast<float>(std::exp(static_cast<double>(log_std[j])));
    for (int i = 0; i < batch; ++i) scale[static_cast<size_t>(i) * action_dim + j] = sigma;
  }
}

void GaussianHeadBackward(const float* scale, const float* d_loc, const float* d_scale, int batch,
                          int action_dim, float* d_net_out, float* d_log_std) {
  const size_t n = static_cast<size_t>(batch) * action_dim;
  if (d_loc != nullptr) {
    for (size_t k = 0; k < n; ++k) d_net_out[k] += d_loc[k];
  }
  if (d_scale == nullptr) return;
  for (int j = 0; j < action_dim; ++j) {
    double g = 0.0;
    for (int i = 0; i < batch; ++i) {
      const size_t k = static_cast<size_t>(i) * action_dim + j;
      g += static_cast<double>(d_scale[k]) * scale[k];
    }
    d_log_std[j] += static_cast<float>(g);
  }
}

void GaussianSample(const float* loc, const float* scale, const float* noise, int n,
                    float* action) {
  for (int k = 0; k < n; ++k) {
    action[k] =
        static_cast<float>(static_cast<double>(loc[k]) + static_cast<double>(scale[k]) * noise[k]);
  }
}

void GaussianSampleBackward(const float* noise, const float* d_action, int n, float* d_loc,
                            float* d_scale) {
  for (int k = 0; k < n; ++k) {
    if (d_loc != nullptr) d_loc[k] += d_action[k];
    if (d_scale != nullptr) d_scale[k] += d_action[k] * noise[k];
  }
}

void GaussianLogProb(const float* loc, const float* scale, const float* action, int batch,
                     int action_dim, float* log_prob) {
  for (int i = 0; i < batch; ++i) {
    double sum = 0.0;
    for (int j = 0; j < action_dim; ++j) {
      const size_t k = static_cast<size_t>(i) * action_dim + j;
      const double sigma = scale[k];
      const double z = (static_cast<double>(action[k]) - loc[k]) / sigma;
      sum += -0.5 * z * z - std::log(sigma) - kHalfLog2Pi;
    }
    log_prob[i] = static_cast<float>(sum);
  }
}

void GaussianLogProbBackward(const float* loc, const float* scale, const float* action,
                             const float* d_log_prob, int batch, int action_dim, float* d_loc,
                             float* d_scale, float* d_action) {
  for (int i = 0; i < batch; ++i) {
    const double g = d_log_prob[i];
    for (int j = 0; j < action_dim; ++j) {
      const size_t k = static_cast<size_t>(i) * action_dim + j;
      const double sigma = scale[k];
      const double diff = static_cast<double>(action[k]) - loc[k];
      const double dmu = diff / (sigma * sigma);  // ∂/∂μ; ∂/∂a is its negative
      if (d_loc != nullptr) d_loc[k] += static_cast<float>(g * dmu);
      if (d_action != nullptr) d_action[k] += static_cast<float>(-g * dmu);
      if (d_scale != nullptr) {
        d_scale[k] += static_cast<float>(g * (diff * diff / (sigma * sigma * sigma) - 1.0 / sigma));
      }
    }
  }
}

double GaussianEntropy(const float* log_std, int action_dim) {
  double h = 0.0;
  for (int j = 0; j < action_dim; ++j) h += static_cast<double>(log_std[j]) + kHalfLog2Pi + 0.5;
  return h;
}

void ClipToActionBounds(const float* action, int n, float* clipped) {
  for (int k = 0; k < n; ++k) clipped[k] = std::clamp(action[k], -1.0f, 1.0f);
}

}  // namespace metapg
