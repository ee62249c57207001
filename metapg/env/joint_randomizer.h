#pragma once

// dm_control's suite/utils/randomizers.py, randomize_limited_and_rotational_joints, for the
// joint types our models use: a limited hinge or slide is drawn uniformly in its range, an
// unlimited hinge uniformly in [-pi, pi]; unlimited slides keep their value. Joints are
// visited in model order, one draw each.

#include <mujoco/mujoco.h>

#include "metapg/core/rng.h"

namespace metapg {

// Throws InternalError for ball and free joints (no model of ours has them).
void RandomizeLimitedAndRotationalJoints(const mjModel* model, mjData* data, Rng& rng);

}  // namespace metapg
