// Plugins that go wrong, for plugin_env_test: built as three libraries from this one file.
//   FAULTY_ABI_VERSION set: reports that ABI version (a mismatch).
//   FAULTY_NO_ENV_SYMBOL: exports the version only.
//   otherwise: environments that fail on purpose, by name:
//     "step_fails"  step 3 of each episode fails with a message
//     "nan_obs"     step 2 returns a NaN observation
//     "create_fails" create refuses mass > 5 ("mass too large")

#include <cmath>
#include <cstdio>
#include <cstring>

#include "metapg/env/plugin_abi.h"

namespace {

struct Counter {
  int steps = 0;
  double mass = 1.0;
};

int Create(const double* params, void** env, char* error, size_t error_size) {
  if (params[0] > 5.0) {
    std::snprintf(error, error_size, "mass too large: %g", params[0]);
    return 1;
  }
  Counter* c = new Counter;
  c->mass = params[0];
  *env = c;
  return 0;
}

int Reset(void* env, uint64_t, int, float* obs, char*, size_t) {
  static_cast<Counter*>(env)->steps = 0;
  obs[0] = 0.0f;
  return 0;
}

int StepFails(void* env, const float* action, float* obs, double* reward, int* terminated,
              char* error, size_t error_size) {
  Counter& c = *static_cast<Counter*>(env);
  if (++c.steps == 3) {
    std::snprintf(error, error_size, "ValueError: the rope broke\nsecond line");
    return 1;
  }
  obs[0] = action[0];
  *reward = 1.0;
  *terminated = 0;
  return 0;
}

int NanObs(void* env, const float*, float* obs, double* reward, int* terminated, char*, size_t) {
  Counter& c = *static_cast<Counter*>(env);
  obs[0] = ++c.steps == 2 ? NAN : 0.0f;
  *reward = 1.0;
  *terminated = 0;
  return 0;
}

void Destroy(void* env) { delete static_cast<Counter*>(env); }

const metapg_plugin_param kParams[] = {{"mass", 1.0, 0.0, 100.0, "a mass"}};
const double kValues[] = {0.5, 1.0, 2.0};
const metapg_plugin_sweep kSweeps[] = {{"mass", "mass", kValues, 3}};

metapg_plugin_env Info(decltype(metapg_plugin_env::step) step) {
  metapg_plugin_env info{};
  info.description = "fails on purpose";
  info.obs_dim = 1;
  info.action_dim = 1;
  info.episode_length = 10;
  info.return_min = 0.0;
  info.return_max = 10.0;
  info.params = kParams;
  info.num_params = 1;
  info.sweeps = kSweeps;
  info.num_sweeps = 1;
  info.create = &Create;
  info.reset = &Reset;
  info.step = step;
  info.destroy = &Destroy;
  return info;
}

const metapg_plugin_env kStepFails = Info(&StepFails);
const metapg_plugin_env kNanObs = Info(&NanObs);

}  // namespace

#ifdef FAULTY_ABI_VERSION
extern "C" uint32_t metapg_plugin_abi_version(void) { return FAULTY_ABI_VERSION; }
#else
extern "C" uint32_t metapg_plugin_abi_version(void) { return METAPG_PLUGIN_ABI_VERSION; }
#endif

#ifndef FAULTY_NO_ENV_SYMBOL
extern "C" const metapg_plugin_env* metapg_plugin_find(const char* name) {
  if (std::strcmp(name, "step_fails") == 0 || std::strcmp(name, "create_fails") == 0) {
    return &kStepFails;
  }
  if (std::strcmp(name, "nan_obs") == 0) return &kNanObs;
  return nullptr;
}
#endif
