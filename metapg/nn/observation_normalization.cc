#include "metapg/nn/observation_normalization.h"

#include <algorithm>
#include <cmath>

namespace metapg {

void NormalizeObservations(const ObservationNormalization& n, const float* obs, int batch,
                           float* out) {
  const int dim = static_cast<int>(n.mean.size());
  for (int i = 0; i < batch; ++i) {
    for (int j = 0; j < dim; ++j) {
      const size_t k = static_cast<size_t>(i) * dim + j;
      const double x = (static_cast<double>(obs[k]) - n.mean[j]) / std::sqrt(n.var[j] + n.epsilon);
      out[k] = static_cast<float>(std::clamp(x, -n.clip, n.clip));
    }
  }
}

}  // namespace metapg
