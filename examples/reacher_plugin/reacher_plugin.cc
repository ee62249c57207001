// dm_control's Reacher (suite/reacher.py, reacher-easy and reacher-hard) as a metapg plugin on
// MuJoCo, a task metapg does not have built in. The model below is this project's own,
// written from the facts of dm_control's reacher.xml (two-link planar arm of 0.12 m and 0.1 m
// capsules, radius 0.01, finger sphere 0.01 at 0.12 m along the hand; hinge joints about z
// with damping 0.01, the wrist limited to +-160 degrees; motors of gear 0.05 and control range
// [-1, 1]; contacts disabled; timestep 0.02 s) without its visual parts.
//
// Task (reacher.py): the shoulder starts uniform in [-pi, pi], the wrist uniform in its range;
// the target at angle ~ U[0, 2 pi), radius ~ U[0.05, 0.2] (x = r sin, y = r cos). Observation:
// position (qpos, 2), to_target (target - finger, x and y), velocity (qvel, 2). Reward 1 while
// the finger-to-target distance is at most the two radii added (target 0.05 easy, 0.015 hard,
// plus the finger's 0.01), else 0: rewards.tolerance with bounds (0, radii) and no margin.
// 1000 steps of 0.02 s (20 s).
//
// Parameters for the generalizability sweeps: the joints' damping and the motors' gear.

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <new>

#include "metapg/env/plugin_abi.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFingerSize = 0.01;

const char kModel[] = R"(<mujoco model="reacher plugin">
  <option timestep="0.02"><flag contact="disable"/></option>
  <default>
    <joint type="hinge" axis="0 0 1" damping="0.01"/>
    <motor gear=".05" ctrlrange="-1 1" ctrllimited="true"/>
  </default>
  <worldbody>
    <body name="arm" pos="0 0 .01">
      <geom name="arm" type="capsule" fromto="0 0 0 0.12 0 0" size=".01"/>
      <joint name="shoulder"/>
      <body name="hand" pos=".12 0 0">
        <geom name="hand" type="capsule" fromto="0 0 0 0.1 0 0" size=".01"/>
        <joint name="wrist" limited="true" range="-160 160"/>
        <body name="finger" pos=".12 0 0">
          <geom name="finger" type="sphere" size=".01"/>
        </body>
      </body>
    </body>
    <geom name="target" pos="0 0 .01" type="sphere" size=".05"/>
  </worldbody>
  <actuator>
    <motor name="shoulder" joint="shoulder"/>
    <motor name="wrist" joint="wrist"/>
  </actuator>
</mujoco>
)";

// xoshiro256** seeded through SplitMix64: a generator whose numbers do not depend on the
// standard library.
struct Generator {
  uint64_t s[4] = {1, 0, 0, 0};
  static uint64_t Mix(uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  void Seed(uint64_t seed) {
    for (uint64_t& w : s) w = seed = Mix(seed);
    if ((s[0] | s[1] | s[2] | s[3]) == 0) s[0] = 1;
  }
  double Uniform(double lo, double hi) {
    const uint64_t r = Rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = Rotl(s[3], 45);
    return lo + (hi - lo) * (static_cast<double>(r >> 11) * 0x1.0p-53);
  }
};

// The compiled model, parsed once per process (a function-local static: thread-safe).
const mjModel* BaseModel(char* error, size_t error_size) {
  static char load_error[512] = "";
  static const mjModel* model = [] {
    mjVFS* vfs = new mjVFS;
    mj_defaultVFS(vfs);
    const mjModel* m = nullptr;
    if (mj_makeEmptyFileVFS(vfs, "reacher.xml", static_cast<int>(sizeof(kModel) - 1)) == 0) {
      std::memcpy(vfs->filedata[mj_findFileVFS(vfs, "reacher.xml")], kModel, sizeof(kModel) - 1);
      m = mj_loadXML("reacher.xml", vfs, load_error, sizeof(load_error));
    } else {
      std::snprintf(load_error, sizeof(load_error), "cannot make a MuJoCo VFS file");
    }
    mj_deleteVFS(vfs);
    delete vfs;
    return m;
  }();
  if (model == nullptr) std::snprintf(error, error_size, "reacher model: %s", load_error);
  return model;
}

struct Reacher {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  double radii = 0.0;
  int finger = -1, target = -1;
  Generator random;
};

void Observe(const Reacher& r, float* obs) {
  const mjData* d = r.data;
  obs[0] = static_cast<float>(d->qpos[0]);
  obs[1] = static_cast<float>(d->qpos[1]);
  obs[2] = static_cast<float>(d->geom_xpos[3 * r.target] - d->geom_xpos[3 * r.finger]);
  obs[3] = static_cast<float>(d->geom_xpos[3 * r.target + 1] - d->geom_xpos[3 * r.finger + 1]);
  obs[4] = static_cast<float>(d->qvel[0]);
  obs[5] = static_cast<float>(d->qvel[1]);
}

int Create(double target_size, const double* params, void** env, char* error, size_t size) {
  const mjModel* base = BaseModel(error, size);
  if (base == nullptr) return 1;
  Reacher* r = new (std::nothrow) Reacher;
  if (r == nullptr) {
    std::snprintf(error, size, "out of memory");
    return 1;
  }
  r->model = mj_copyModel(nullptr, base);
  r->data = r->model ? mj_makeData(r->model) : nullptr;
  if (r->data == nullptr) {
    if (r->model) mj_deleteModel(r->model);
    delete r;
    std::snprintf(error, size, "mj_copyModel or mj_makeData failed");
    return 1;
  }
  mjModel* m = r->model;
  r->finger = mj_name2id(m, mjOBJ_GEOM, "finger");
  r->target = mj_name2id(m, mjOBJ_GEOM, "target");
  // params: damping, gear (declaration order)
  for (int j = 0; j < m->nv; ++j) m->dof_damping[j] = params[0];
  for (int a = 0; a < m->nu; ++a) m->actuator_gear[a * 6] = params[1];
  m->geom_size[3 * r->target] = target_size;
  r->radii = target_size + kFingerSize;
  *env = r;
  return 0;
}

int CreateEasy(const double* p, void** env, char* e, size_t s) {
  return Create(0.05, p, env, e, s);
}
int CreateHard(const double* p, void** env, char* e, size_t s) {
  return Create(0.015, p, env, e, s);
}

int Reset(void* env, uint64_t seed, int has_seed, float* obs, char*, size_t) {
  Reacher& r = *static_cast<Reacher*>(env);
  if (has_seed) r.random.Seed(seed);
  mj_resetData(r.model, r.data);
  // randomize_limited_and_rotational_joints: the shoulder is unlimited, the wrist limited
  r.data->qpos[0] = r.random.Uniform(-kPi, kPi);
  r.data->qpos[1] = r.random.Uniform(r.model->jnt_range[2], r.model->jnt_range[3]);
  const double angle = r.random.Uniform(0.0, 2.0 * kPi);
  const double radius = r.random.Uniform(0.05, 0.20);
  r.model->geom_pos[3 * r.target] = radius * std::sin(angle);
  r.model->geom_pos[3 * r.target + 1] = radius * std::cos(angle);
  mj_forward(r.model, r.data);
  Observe(r, obs);
  return 0;
}

int Step(void* env, const float* action, float* obs, double* reward, int* terminated, char* error,
         size_t size) {
  Reacher& r = *static_cast<Reacher*>(env);
  r.data->ctrl[0] = action[0];
  r.data->ctrl[1] = action[1];
  for (int w = 0; w < mjNWARNING; ++w) r.data->warning[w].number = 0;
  mj_step(r.model, r.data);
  if (r.data->warning[mjWARN_BADQACC].number > 0 || r.data->warning[mjWARN_BADQVEL].number > 0 ||
      r.data->warning[mjWARN_BADQPOS].number > 0) {
    std::snprintf(error, size, "MuJoCo found a bad state and reset it");
    return 1;
  }
  // reward after the step, on the state the observation shows (dm_control: get_reward after
  // physics steps, forward done by mj_step's next position stage)
  mj_kinematics(r.model, r.data);
  const double dx = r.data->geom_xpos[3 * r.target] - r.data->geom_xpos[3 * r.finger];
  const double dy = r.data->geom_xpos[3 * r.target + 1] - r.data->geom_xpos[3 * r.finger + 1];
  *reward = std::sqrt(dx * dx + dy * dy) <= r.radii ? 1.0 : 0.0;
  *terminated = 0;
  Observe(r, obs);
  return 0;
}

void Destroy(void* env) {
  Reacher* r = static_cast<Reacher*>(env);
  mj_deleteData(r->data);
  mj_deleteModel(r->model);
  delete r;
}

const metapg_plugin_param kParams[] = {
    {"damping", 0.01, 0.0, 1.0, "damping of both hinge joints (N m s/rad)"},
    {"gear", 0.05, 0.001, 1.0, "gear of both motors: torque per unit of control (N m)"},
};
// each about its default, x1/4 .. x4 on a log scale
const double kDamping[] = {0.0025, 0.005, 0.01, 0.02, 0.04};
const double kGear[] = {0.0125, 0.025, 0.05, 0.1, 0.2};
const metapg_plugin_sweep kSweeps[] = {
    {"damping", "damping", kDamping, 5},
    {"gear", "gear", kGear, 5},
};

metapg_plugin_env Info(const char* description, decltype(metapg_plugin_env::create) create) {
  metapg_plugin_env info{};
  info.description = description;
  info.obs_dim = 6;
  info.action_dim = 2;
  info.episode_length = 1000;
  info.control_timestep = 0.02;
  // a reward in {0, 1} each of 1000 steps
  info.return_min = 0.0;
  info.return_max = 1000.0;
  info.reward_min = 0.0;
  info.reward_max = 1.0;
  info.params = kParams;
  info.num_params = 2;
  info.sweeps = kSweeps;
  info.num_sweeps = 2;
  info.create = create;
  info.reset = &Reset;
  info.step = &Step;
  info.destroy = &Destroy;
  return info;
}

const metapg_plugin_env kEasy = Info("dm_control reacher-easy (target radius 0.05)", &CreateEasy);
const metapg_plugin_env kHard = Info("dm_control reacher-hard (target radius 0.015)", &CreateHard);

}  // namespace

extern "C" METAPG_PLUGIN_EXPORT uint32_t metapg_plugin_abi_version(void) {
  return METAPG_PLUGIN_ABI_VERSION;
}

extern "C" METAPG_PLUGIN_EXPORT const metapg_plugin_env* metapg_plugin_find(const char* name) {
  if (std::strcmp(name, "") == 0 || std::strcmp(name, "easy") == 0) return &kEasy;
  if (std::strcmp(name, "hard") == 0) return &kHard;
  return nullptr;
}
