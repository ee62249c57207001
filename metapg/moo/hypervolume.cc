#include "metapg/moo/hypervolume.h"

#include <algorithm>
#include <pagmo/utils/hypervolume.hpp>

#include "metapg/core/check.h"

namespace metapg {
namespace {

// Exact 2-D hypervolume: sweep by descending first objective; each point that raises the
// best second objective seen so far adds the rectangle between it and the staircase.
double Hypervolume2d(std::vector<Objectives> points, const Objectives& reference) {
  std::sort(points.begin(), points.end(), [](const Objectives& a, const Objectives& b) {
    return a[0] != b[0] ? a[0] > b[0] : a[1] > b[1];
  });
  double volume = 0.0;
  double best_second = reference[1];
  for (const Objectives& p : points) {
    if (p[1] > best_second) {
      volume += (p[0] - reference[0]) * (p[1] - best_second);
      best_second = p[1];
    }
  }
  return volume;
}

}  // namespace

double Hypervolume(const std::vector<Objectives>& points, const Objectives& reference) {
  const size_t m = reference.size();
  METAPG_CHECK(m >= 2) << "hypervolume needs two or more objectives, got " << m;
  std::vector<Objectives> counted;
  for (const Objectives& p : points) {
    METAPG_CHECK(p.size() == m) << "point of size " << p.size() << ", reference of size " << m;
    bool above = true;
    for (size_t k = 0; k < m && above; ++k) above = p[k] > reference[k];  // false on NaN
    if (above) counted.push_back(p);
  }
  if (counted.empty()) return 0.0;
  if (m == 2) return Hypervolume2d(std::move(counted), reference);

  // pagmo minimizes: negate both the points and the reference.
  for (Objectives& p : counted) {
    for (double& v : p) v = -v;
  }
  Objectives negated_reference = reference;
  for (double& v : negated_reference) v = -v;
  return pagmo::hypervolume(counted, /*verify=*/true).compute(negated_reference);
}

}  // namespace metapg
