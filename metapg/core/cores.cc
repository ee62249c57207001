#include "metapg/core/cores.h"

#include <algorithm>
#include <thread>

namespace metapg {

int CountOrCores(int requested) {
  if (requested > 0) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace metapg
