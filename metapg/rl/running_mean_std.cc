#include "metapg/rl/running_mean_std.h"

#include "metapg/core/check.h"

namespace metapg {

RunningMeanStd::RunningMeanStd(int dim, double initial_count)
    : mean_(dim, 0.0), var_(dim, 1.0), count_(initial_count), batch_mean_(dim), batch_var_(dim) {
  METAPG_CHECK(dim >= 0 && initial_count > 0.0)
      << "RunningMeanStd(" << dim << ", " << initial_count << ")";
}

void RunningMeanStd::Update(const float* rows, int count) {
  if (count <= 0) return;
  const int d = dim();
  for (int j = 0; j < d; ++j) {
    double sum = 0.0;
    for (int i = 0; i < count; ++i) sum += rows[static_cast<size_t>(i) * d + j];
    const double m = sum / count;
    double sq = 0.0;
    for (int i = 0; i < count; ++i) {
      const double x = rows[static_cast<size_t>(i) * d + j] - m;
      sq += x * x;
    }
    batch_mean_[j] = m;
    batch_var_[j] = sq / count;  // population variance, as numpy's x.var()
  }
  UpdateFromMoments(batch_mean_.data(), batch_var_.data(), count);
}

void RunningMeanStd::UpdateFromMoments(const double* batch_mean, const double* batch_var,
                                       double batch_count) {
  const double total = count_ + batch_count;
  for (int j = 0; j < dim(); ++j) {
    const double delta = batch_mean[j] - mean_[j];
    const double m2 = var_[j] * count_ + batch_var[j] * batch_count +
                      delta * delta * count_ * batch_count / total;
    mean_[j] += delta * batch_count / total;
    var_[j] = m2 / total;
  }
  count_ = total;
}

}  // namespace metapg
