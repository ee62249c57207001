#include "metapg/env/joint_randomizer.h"

#include <numbers>

#include "metapg/core/check.h"

namespace metapg {

void RandomizeLimitedAndRotationalJoints(const mjModel* model, mjData* data, Rng& rng) {
  for (int j = 0; j < model->njnt; ++j) {
    const int type = model->jnt_type[j];
    METAPG_CHECK(type == mjJNT_HINGE || type == mjJNT_SLIDE) << "joint " << j;
    const int adr = model->jnt_qposadr[j];
    const bool limited = model->jnt_limited[j];
    if (limited) {
      data->qpos[adr] = rng.Uniform(model->jnt_range[2 * j], model->jnt_range[2 * j + 1]);
    } else if (type == mjJNT_HINGE) {
      data->qpos[adr] = rng.Uniform(-std::numbers::pi, std::numbers::pi);
    }
  }
}

}  // namespace metapg
