#include "metapg/nn/categorical.h"

#include <cmath>

namespace metapg {

void CategoricalLogSoftmax(const float* logits, int batch, int n, float* log_probs) {
  for (int i = 0; i < batch; ++i) {
    const float* row = logits + static_cast<long>(i) * n;
    double max = row[0];
    for (int j = 1; j < n; ++j) max = std::fmax(max, static_cast<double>(row[j]));
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += std::exp(row[j] - max);
    const double log_z = max + std::log(sum);
    float* out = log_probs + static_cast<long>(i) * n;
    for (int j = 0; j < n; ++j) out[j] = static_cast<float>(row[j] - log_z);
  }
}

void CategoricalLogSoftmaxBackward(const float* log_probs, const float* d_log_probs, int batch,
                                   int n, float* d_logits) {
  for (int i = 0; i < batch; ++i) {
    const long base = static_cast<long>(i) * n;
    double total = 0.0;
    for (int j = 0; j < n; ++j) total += d_log_probs[base + j];
    for (int j = 0; j < n; ++j) {
      d_logits[base + j] +=
          static_cast<float>(d_log_probs[base + j] - std::exp(double{log_probs[base + j]}) * total);
    }
  }
}

void CategoricalProbs(const float* log_probs, int count, float* probs) {
  for (int i = 0; i < count; ++i) probs[i] = static_cast<float>(std::exp(double{log_probs[i]}));
}

void CategoricalSample(const float* log_probs, const float* uniform, int batch, int n,
                       float* index) {
  for (int i = 0; i < batch; ++i) {
    const float* row = log_probs + static_cast<long>(i) * n;
    double total = 0.0;
    for (int j = 0; j < n; ++j) total += std::exp(double{row[j]});
    const double u = uniform[i] * total;
    double cumulative = 0.0;
    int pick = n - 1;
    for (int j = 0; j < n - 1; ++j) {
      cumulative += std::exp(double{row[j]});
      if (cumulative > u) {
        pick = j;
        break;
      }
    }
    index[i] = static_cast<float>(pick);
  }
}

void CategoricalMode(const float* scores, int batch, int n, float* index) {
  for (int i = 0; i < batch; ++i) {
    const float* row = scores + static_cast<long>(i) * n;
    int best = 0;
    for (int j = 1; j < n; ++j) {
      if (row[j] > row[best]) best = j;
    }
    index[i] = static_cast<float>(best);
  }
}

void CategoricalEntropy(const float* log_probs, int batch, int n, float* entropy) {
  for (int i = 0; i < batch; ++i) {
    const float* row = log_probs + static_cast<long>(i) * n;
    double h = 0.0;
    for (int j = 0; j < n; ++j) h -= std::exp(double{row[j]}) * row[j];
    entropy[i] = static_cast<float>(h);
  }
}

float UniformFromNormal(float x) {
  // keep u strictly below 1 so that the inverse-CDF search never reads past the last action
  const double u = 0.5 * std::erfc(-double{x} / std::sqrt(2.0));
  return static_cast<float>(std::fmin(u, 1.0 - 1e-7));
}

}  // namespace metapg
