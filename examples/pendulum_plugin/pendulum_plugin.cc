// Gymnasium's Pendulum-v1 as a metapg plugin (metapg/env/plugin_abi.h): the same task as the
// built-in `pendulum_v1`, written against the C ABI alone, so that a test can show the plugin
// path is exact. Build: the project's CMake builds it as build/examples/pendulum_plugin.so;
// on its own, `c++ -std=c++17 -O2 -shared -fPIC -I METAPG_SOURCE pendulum_plugin.cc -o
// pendulum_plugin.so`. Run: `metapg train --env plugin:build/examples/pendulum_plugin.so`.
//
// The initial state is drawn with xoshiro256** seeded through SplitMix64, the generator
// metapg's own tasks use, so that the same seed gives the built-in's episodes. A task of your
// own may use any generator, seeded from reset's seed.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>

#include "metapg/env/plugin_abi.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxSpeed = 8.0;
constexpr double kMaxTorque = 2.0;
constexpr double kDt = 0.05;
constexpr double kGravity = 10.0;

uint64_t SplitMix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

struct Generator {
  uint64_t s[4] = {1, 0, 0, 0};

  void Seed(uint64_t seed) {
    for (uint64_t& word : s) word = seed = SplitMix(seed);
    if ((s[0] | s[1] | s[2] | s[3]) == 0) s[0] = 1;
  }
  uint64_t Next() {
    const uint64_t result = Rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = Rotl(s[3], 45);
    return result;
  }
  double Uniform(double low, double high) {
    return low + (high - low) * (static_cast<double>(Next() >> 11) * 0x1.0p-53);
  }
};

struct Pendulum {
  double mass = 1.0;
  double length = 1.0;
  double theta = 0.0;
  double theta_dot = 0.0;
  Generator random;
};

// ((x + pi) mod 2pi) - pi, with Python's modulo (the result takes the divisor's sign).
double AngleNormalize(double x) {
  double r = std::fmod(x + kPi, 2.0 * kPi);
  if (r < 0.0) r += 2.0 * kPi;
  return r - kPi;
}

double Clip(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

void Observe(const Pendulum& p, float* obs) {
  obs[0] = static_cast<float>(std::cos(p.theta));
  obs[1] = static_cast<float>(std::sin(p.theta));
  obs[2] = static_cast<float>(p.theta_dot);
}

int Create(const double* params, void** env, char* error, size_t error_size) {
  Pendulum* p = new (std::nothrow) Pendulum;
  if (p == nullptr) {
    std::snprintf(error, error_size, "out of memory");
    return 1;
  }
  p->mass = params[0];
  p->length = params[1];
  *env = p;
  return 0;
}

int Reset(void* env, uint64_t seed, int has_seed, float* obs, char*, size_t) {
  Pendulum& p = *static_cast<Pendulum*>(env);
  if (has_seed) p.random.Seed(seed);
  p.theta = p.random.Uniform(-kPi, kPi);
  p.theta_dot = p.random.Uniform(-1.0, 1.0);
  Observe(p, obs);
  return 0;
}

int Step(void* env, const float* action, float* obs, double* reward, int* terminated, char*,
         size_t) {
  Pendulum& p = *static_cast<Pendulum*>(env);
  const double u = Clip(kMaxTorque * static_cast<double>(action[0]), -kMaxTorque, kMaxTorque);
  const double th = AngleNormalize(p.theta);
  *reward = -(th * th + 0.1 * p.theta_dot * p.theta_dot + 0.001 * (u * u));
  const double acceleration = 3.0 * kGravity / (2.0 * p.length) * std::sin(p.theta) +
                              3.0 / (p.mass * p.length * p.length) * u;
  p.theta_dot = Clip(p.theta_dot + acceleration * kDt, -kMaxSpeed, kMaxSpeed);
  p.theta += p.theta_dot * kDt;
  Observe(p, obs);
  *terminated = 0;
  return 0;
}

void Destroy(void* env) { delete static_cast<Pendulum*>(env); }

const metapg_plugin_param kParams[] = {
    {"mass", 1.0, 1e-3, 1e3, "pendulum mass (kg)"},
    {"length", 1.0, 1e-3, 1e3, "pendulum length (m)"},
};
// Table 2 of the MetaPG paper: mass and length swept one at a time.
const double kSweepValues[] = {.1, .2, .4, .5, .75, 1, 1.5, 2, 3, 5, 7.5, 10};
const metapg_plugin_sweep kSweeps[] = {
    {"mass", "mass", kSweepValues, 12},
    {"length", "length", kSweepValues, 12},
};

metapg_plugin_env MakeInfo(int episode_length) {
  metapg_plugin_env info{};
  info.description = "Gymnasium Pendulum-v1 as a plugin";
  info.obs_dim = 3;
  info.action_dim = 1;
  info.num_actions = 0;
  info.episode_length = episode_length;
  info.can_terminate = 0;
  info.control_timestep = kDt;
  info.return_min = -2000.0;
  info.return_max = 0.0;
  info.reward_min = -(kPi * kPi + 6.4 + 0.004);
  info.reward_max = 0.0;
  info.params = kParams;
  info.num_params = 2;
  info.sweeps = kSweeps;
  info.num_sweeps = 2;
  info.create = &Create;
  info.reset = &Reset;
  info.step = &Step;
  info.destroy = &Destroy;
  return info;
}

// Gymnasium's 200-step TimeLimit (the built-in pendulum_v1), and the paper's 2,000 steps.
const metapg_plugin_env kPendulumV1 = MakeInfo(200);
const metapg_plugin_env kPendulumPaper = MakeInfo(2000);

}  // namespace

extern "C" METAPG_PLUGIN_EXPORT uint32_t metapg_plugin_abi_version(void) {
  return METAPG_PLUGIN_ABI_VERSION;
}

extern "C" METAPG_PLUGIN_EXPORT const metapg_plugin_env* metapg_plugin_find(const char* name) {
  if (std::strcmp(name, "") == 0 || std::strcmp(name, "pendulum_v1") == 0) return &kPendulumV1;
  if (std::strcmp(name, "pendulum") == 0) return &kPendulumPaper;
  return nullptr;
}
