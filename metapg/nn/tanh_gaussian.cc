#include "metapg/nn/tanh_gaussian.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "metapg/nn/tanh_gaussian_vector.h"
#include "metapg/tensor/product_engine.h"

namespace metapg {
namespace {

constexpr double kLog2 = 0.69314718055994530942;
constexpr double kHalfLog2Pi = 0.91893853320467274178;
constexpr double kSqrtHalf = 0.70710678118654752440;

// The clip as ACME computes it, from the float threshold: c = double(0.999f),
// atanh(c), and log(1 - c) (1 - 0.999f is exact in float, so this is ACME's float value).
constexpr double kAtanhClip = 3.800207607813536;
constexpr double kLogTailWidth = -6.907768153668287;

// Below this, Phi(w) uses the asymptotic series; erfc is accurate down to it in double.
constexpr double kFarTail = -30.0;

double Softplus(double x) { return std::fmax(x, 0.0) + std::log1p(std::exp(-std::fabs(x))); }

double Sigmoid(double x) {
  if (x >= 0.0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

// 1 - 1/w^2 + 3/w^4 - 15/w^6 + 105/w^8: Phi(w) ~ phi(w) / (-w) * series for w -> -inf; the
// next term is ~1e-12 relative at w = -30.
double TailSeries(double w) {
  const double r = 1.0 / (w * w);
  return 1.0 + r * (-1.0 + r * (3.0 + r * (-15.0 + r * 105.0)));
}

// log Phi(w), the standard normal log-CDF, stable for every finite w.
double LogNdtr(double w) {
  if (w > 5.0) return std::log1p(-0.5 * std::erfc(w * kSqrtHalf));
  if (w > kFarTail) return std::log(0.5 * std::erfc(-w * kSqrtHalf));
  return -0.5 * w * w - std::log(-w) - kHalfLog2Pi + std::log(TailSeries(w));
}

// d/dw log Phi(w) = phi(w) / Phi(w).
double DLogNdtr(double w) {
  if (w > kFarTail) return std::exp(-0.5 * w * w - kHalfLog2Pi) / (0.5 * std::erfc(-w * kSqrtHalf));
  return -w / TailSeries(w);
}

// The tails are both log Phi(w) - log(0.001): w = (-atanh(c) - loc) / scale on the left,
// w = (loc - atanh(c)) / scale on the right (1 - Phi(x) = Phi(-x)).
double TailArg(bool left, double loc, double scale) {
  return left ? (-kAtanhClip - loc) / scale : (loc - kAtanhClip) / scale;
}

double InsideLogProb(double a, double loc, double scale) {
  const double u = std::atanh(a);
  const double z = (u - loc) / scale;
  const double log_det = 2.0 * (kLog2 - u - Softplus(-2.0 * u));
  return -0.5 * z * z - std::log(scale) - kHalfLog2Pi - log_det;
}

// One element's term of log_prob, inside the clip or in a tail (NaN goes inside, giving NaN).
double ElementLogProb(float a, double m, double s) {
  if (a <= -kLogProbClip || a >= kLogProbClip) {
    return LogNdtr(TailArg(/*left=*/a <= -kLogProbClip, m, s)) - kLogTailWidth;
  }
  return InsideLogProb(a, m, s);
}

struct ElementGradients {
  double loc, scale, action;
};

ElementGradients ElementLogProbGradients(float a, double m, double s) {
  if (a <= -kLogProbClip || a >= kLogProbClip) {
    const bool left = a <= -kLogProbClip;
    const double w = TailArg(left, m, s);
    const double dw = DLogNdtr(w);
    return {left ? -dw / s : dw / s, -dw * w / s, 0.0};
  }
  const double ad = a;
  const double z = (std::atanh(ad) - m) / s;
  // d/du of the log-density is -z/s + 2 tanh(u), and du/da = 1 / (1 - a^2).
  return {z / s, (z * z - 1.0) / s, (-z / s + 2.0 * ad) / (1.0 - ad * ad)};
}

// Inside a reduced-precision update the head's libm calls run 8 doubles at a time
// (tanh_gaussian_vector.h), in chunks of this many elements held on the stack; the rest of each
// expression, the tails and the sums stay here, in the scalar path's order.
constexpr int kChunk = 256;

bool UseVectorHead() {
  if (!ReducedPrecisionInstalled() || !vector_head::Available() ||
      !vector_head::EnabledOnThisThread()) {
    return false;
  }
  vector_head::CountVectorCall();
  return true;
}

void VectorPolicyHeadForward(const float* net_out, int batch, int action_dim, float* loc,
                             float* scale) {
  float raw[kChunk];
  const int n = batch * action_dim;
  for (int k0 = 0; k0 < n; k0 += kChunk) {
    const int count = std::min(kChunk, n - k0);
    for (int j = 0; j < count; ++j) {
      const int b = (k0 + j) / action_dim, i = (k0 + j) % action_dim;
      const float* row = net_out + static_cast<size_t>(b) * 2 * action_dim;
      loc[k0 + j] = row[i];
      raw[j] = row[action_dim + i];
    }
    vector_head::SoftplusPlus(raw, count, kMinScale, scale + k0);
  }
}

void VectorPolicyHeadBackward(const float* net_out, const float* d_loc, const float* d_scale,
                              int batch, int action_dim, float* d_net_out) {
  float raw[kChunk];
  double sigmoid[kChunk];
  const int n = batch * action_dim;
  for (int k0 = 0; k0 < n; k0 += kChunk) {
    const int count = std::min(kChunk, n - k0);
    if (d_scale != nullptr) {
      for (int j = 0; j < count; ++j) {
        const int b = (k0 + j) / action_dim, i = (k0 + j) % action_dim;
        raw[j] = net_out[static_cast<size_t>(b) * 2 * action_dim + action_dim + i];
      }
      vector_head::Sigmoid(raw, count, sigmoid);
    }
    for (int j = 0; j < count; ++j) {
      const int k = k0 + j, b = k / action_dim, i = k % action_dim;
      const size_t row = static_cast<size_t>(b) * 2 * action_dim;
      if (d_loc != nullptr) d_net_out[row + i] += d_loc[k];
      if (d_scale != nullptr) {
        d_net_out[row + action_dim + i] += static_cast<float>(d_scale[k] * sigmoid[j]);
      }
    }
  }
}

void VectorLogProb(const float* loc, const float* scale, const float* action, int batch,
                   int action_dim, float* log_prob) {
  double term[kChunk];
  uint8_t in_tail[kChunk];
  const int n = batch * action_dim;
  double sum = 0.0;
  for (int k0 = 0; k0 < n; k0 += kChunk) {
    const int count = std::min(kChunk, n - k0);
    vector_head::InsideLogProb(loc + k0, scale + k0, action + k0, count, term, in_tail);
    for (int j = 0; j < count; ++j) {
      const int k = k0 + j;
      sum += in_tail[j] ? ElementLogProb(action[k], loc[k], scale[k]) : term[j];
      if (k % action_dim == action_dim - 1) {
        log_prob[k / action_dim] = static_cast<float>(sum);
        sum = 0.0;
      }
    }
  }
}

void VectorLogProbBackward(const float* loc, const float* scale, const float* action,
                           const float* d_log_prob, int batch, int action_dim, float* d_loc,
                           float* d_scale, float* d_action) {
  double g_loc[kChunk], g_scale[kChunk], g_action[kChunk];
  uint8_t in_tail[kChunk];
  const int n = batch * action_dim;
  for (int k0 = 0; k0 < n; k0 += kChunk) {
    const int count = std::min(kChunk, n - k0);
    vector_head::InsideLogProbGradients(loc + k0, scale + k0, action + k0, count, g_loc, g_scale,
                                        g_action, in_tail);
    for (int j = 0; j < count; ++j) {
      const int k = k0 + j;
      const double g = d_log_prob[k / action_dim];
      if (in_tail[j]) {
        const ElementGradients e = ElementLogProbGradients(action[k], loc[k], scale[k]);
        g_loc[j] = e.loc;
        g_scale[j] = e.scale;
        g_action[j] = e.action;
      }
      if (d_loc != nullptr) d_loc[k] += static_cast<float>(g * g_loc[j]);
      if (d_scale != nullptr) d_scale[k] += static_cast<float>(g * g_scale[j]);
      if (d_action != nullptr) d_action[k] += static_cast<float>(g * g_action[j]);
    }
  }
}

}  // namespace

void PolicyHeadForward(const float* net_out, int batch, int action_dim, float* loc, float* scale) {
  if (UseVectorHead()) return VectorPolicyHeadForward(net_out, batch, action_dim, loc, scale);
  for (int b = 0; b < batch; ++b) {
    const float* row = net_out + static_cast<size_t>(b) * 2 * action_dim;
    float* loc_row = loc + static_cast<size_t>(b) * action_dim;
    float* scale_row = scale + static_cast<size_t>(b) * action_dim;
    for (int i = 0; i < action_dim; ++i) {
      loc_row[i] = row[i];
      scale_row[i] = static_cast<float>(Softplus(row[action_dim + i]) + kMinScale);
    }
  }
}

void PolicyHeadBackward(const float* net_out, const float* d_loc, const float* d_scale, int batch,
                        int action_dim, float* d_net_out) {
  if (UseVectorHead()) {
    return VectorPolicyHeadBackward(net_out, d_loc, d_scale, batch, action_dim, d_net_out);
  }
  for (int b = 0; b < batch; ++b) {
    const size_t row = static_cast<size_t>(b) * 2 * action_dim;
    const size_t half = static_cast<size_t>(b) * action_dim;
    for (int i = 0; i < action_dim; ++i) {
      if (d_loc != nullptr) d_net_out[row + i] += d_loc[half + i];
      if (d_scale != nullptr) {
        d_net_out[row + action_dim + i] +=
            static_cast<float>(d_scale[half + i] * Sigmoid(net_out[row + action_dim + i]));
      }
    }
  }
}

void TanhGaussianSample(const float* loc, const float* scale, const float* noise, int n,
                        float* action) {
  if (UseVectorHead()) return vector_head::Sample(loc, scale, noise, n, action);
  for (int i = 0; i < n; ++i) {
    action[i] = static_cast<float>(
        std::tanh(static_cast<double>(loc[i]) + static_cast<double>(scale[i]) * noise[i]));
  }
}

void TanhGaussianSampleBackward(const float* action, const float* noise, const float* d_action,
                                int n, float* d_loc, float* d_scale) {
  for (int i = 0; i < n; ++i) {
    const double a = action[i];
    const double d_u = d_action[i] * (1.0 - a * a);
    if (d_loc != nullptr) d_loc[i] += static_cast<float>(d_u);
    if (d_scale != nullptr) d_scale[i] += static_cast<float>(d_u * noise[i]);
  }
}

void TanhGaussianLogProb(const float* loc, const float* scale, const float* action, int batch,
                         int action_dim, float* log_prob) {
  if (UseVectorHead()) return VectorLogProb(loc, scale, action, batch, action_dim, log_prob);
  for (int b = 0; b < batch; ++b) {
    double sum = 0.0;
    for (int i = 0; i < action_dim; ++i) {
      const size_t k = static_cast<size_t>(b) * action_dim + i;
      sum += ElementLogProb(action[k], loc[k], scale[k]);
    }
    log_prob[b] = static_cast<float>(sum);
  }
}

void TanhGaussianLogProbBackward(const float* loc, const float* scale, const float* action,
                                 const float* d_log_prob, int batch, int action_dim, float* d_loc,
                                 float* d_scale, float* d_action) {
  if (UseVectorHead()) {
    return VectorLogProbBackward(loc, scale, action, d_log_prob, batch, action_dim, d_loc, d_scale,
                                 d_action);
  }
  for (int b = 0; b < batch; ++b) {
    const double g = d_log_prob[b];
    for (int i = 0; i < action_dim; ++i) {
      const size_t k = static_cast<size_t>(b) * action_dim + i;
      const ElementGradients e = ElementLogProbGradients(action[k], loc[k], scale[k]);
      if (d_loc != nullptr) d_loc[k] += static_cast<float>(g * e.loc);
      if (d_scale != nullptr) d_scale[k] += static_cast<float>(g * e.scale);
      if (d_action != nullptr) d_action[k] += static_cast<float>(g * e.action);
    }
  }
}

void TanhGaussianMode(const float* loc, int n, float* action) {
  for (int i = 0; i < n; ++i) action[i] = std::tanh(loc[i]);
}

}  // namespace metapg
