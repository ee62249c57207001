#pragma once

// Helpers shared by the LibTorch oracle tests of metapg/nn (test-only, links LibTorch).

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace metapg::testing_util {

// Double tensor of the given shape copied from float data.
inline torch::Tensor ToTorch(const float* data, std::vector<int64_t> shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  std::vector<double> v(data, data + n);
  return torch::tensor(v, torch::kFloat64).reshape(shape);
}

// Expects ours (float) to equal the double reference within rel * (|ref| + max|ref|): a
// relative tolerance with a floor at the reference's scale, so entries that nearly cancel
// do not demand more than float precision of the whole computation.
inline void ExpectClose(const float* ours, const torch::Tensor& reference, double rel,
                        const std::string& what) {
  const torch::Tensor ref = reference.detach().to(torch::kFloat64).contiguous().reshape({-1});
  const int64_t n = ref.numel();
  const double* r = ref.data_ptr<double>();
  double scale = 0.0;
  for (int64_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(r[i]));
  int failures = 0;
  for (int64_t i = 0; i < n && failures < 10; ++i) {
    const double tol = rel * (std::abs(r[i]) + scale) + 1e-30;
    if (!(std::abs(ours[i] - r[i]) <= tol)) {
      ADD_FAILURE() << what << "[" << i << "]: ours " << ours[i] << " torch " << r[i] << " tol "
                    << tol;
      ++failures;
    }
  }
}

}  // namespace metapg::testing_util
