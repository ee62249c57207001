#include "metapg/moo/objectives.h"

#include <cmath>

#include "metapg/core/check.h"

namespace metapg {

bool Better(double x, double y) {
  if (std::isnan(x)) return false;
  if (std::isnan(y)) return true;
  return x > y;
}

bool Dominates(const Objectives& a, const Objectives& b) {
  METAPG_CHECK(a.size() == b.size())
      << "objective vectors of sizes " << a.size() << " and " << b.size();
  bool better_somewhere = false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (Better(b[i], a[i])) return false;
    if (Better(a[i], b[i])) better_somewhere = true;
  }
  return better_somewhere;
}

}  // namespace metapg
