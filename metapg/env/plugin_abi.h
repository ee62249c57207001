/* The C ABI of an environment plugin: a shared library that metapg loads for
 * `--env plugin:PATH.so[:NAME]`. Plain C, so that a plugin can be written in C or C++ and
 * built with any compiler; it needs only this header, never metapg's.
 *
 * A plugin exports two functions:
 *
 *   METAPG_PLUGIN_EXPORT uint32_t metapg_plugin_abi_version(void);  // METAPG_PLUGIN_ABI_VERSION
 *   METAPG_PLUGIN_EXPORT const metapg_plugin_env* metapg_plugin_find(const char* name);
 *
 * (extern "C" in C++).
 *
 * metapg checks the version before it reads anything else; a mismatch is refused with both
 * numbers. metapg_plugin_env returns the environment called `name` ("" when the user gave no
 * NAME: the plugin's default), or NULL when it has none by that name. The returned struct and
 * everything it points to must live as long as the library is loaded.
 *
 * Calls. One `create` per environment instance, with that instance's parameter values (one
 * per declared parameter, in declaration order). Then for each episode: `reset`, then up to
 * episode_length `step`s; metapg counts the steps and truncates at the limit itself. An
 * instance is only used by one thread at a time, but different instances may be stepped on
 * different threads at once: keep no mutable global state.
 *
 * Seeds. `reset` receives a seed on the instance's first episode (has_seed = 1) and none on the
 * later ones (has_seed = 0, continue your own random stream), as Gymnasium's reset(seed=) is
 * used. The seed is derived from the run's seeds, so the same run gives the same episodes.
 *
 * Actions. Continuous (num_actions == 0): action_dim values, already clipped to [-1, 1]; map
 * them to your actuator range. Discrete (num_actions > 0, action_dim == 1): action[0] is the
 * index, an integer in [0, num_actions) stored as a float.
 *
 * Errors. `create`, `reset` and `step` return 0 on success; on failure they return nonzero and
 * write a one-line message into error[0, error_size) (NUL-terminated). A failed `create` stops
 * the run before it starts; a failed reset or step fails that evaluation, with the message.
 * Non-finite observations or rewards are detected by metapg and fail the evaluation.
 */
#ifndef METAPG_ENV_PLUGIN_ABI_H_
#define METAPG_ENV_PLUGIN_ABI_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Put on the two exported functions, so that they stay visible when the plugin is built with
 * -fvisibility=hidden (as the examples are, to export nothing else). */
#define METAPG_PLUGIN_EXPORT __attribute__((visibility("default")))

/* Raised whenever a struct below changes layout or a call changes meaning. */
#define METAPG_PLUGIN_ABI_VERSION 1u

/* A physical parameter that can be perturbed (the generalizability sweeps vary it). */
typedef struct metapg_plugin_param {
  const char* name;
  double default_value; /* the training value unless the user's env name overrides it */
  double min_value;     /* accepted values, inclusive */
  double max_value;
  const char* description;
} metapg_plugin_param;

/* One generalizability sweep: `param` takes each value in turn, the others stay at their
 * training values. */
typedef struct metapg_plugin_sweep {
  const char* name;
  const char* param;
  const double* values;
  int num_values;
} metapg_plugin_sweep;

typedef struct metapg_plugin_env {
  const char* description;
  int obs_dim;
  int action_dim;     /* 1 for a discrete task */
  int num_actions;    /* 0: continuous actions; n > 0: discrete, indices 0..n-1 */
  int episode_length; /* the time limit in steps */
  int can_terminate;  /* 1 when an episode can end in a terminal state before the limit */
  double control_timestep;
  /* episode returns are clipped to [return_min, return_max] and mapped to [0, 1] for fitness */
  double return_min;
  double return_max;
  /* the range one step's reward lies in, for the documentation and checks */
  double reward_min;
  double reward_max;
  const metapg_plugin_param* params;
  int num_params;
  const metapg_plugin_sweep* sweeps;
  int num_sweeps;

  /* Writes a new instance to *env. params: num_params values in declaration order. */
  int (*create)(const double* params, void** env, char* error, size_t error_size);
  /* Starts an episode; writes obs_dim floats to obs. */
  int (*reset)(void* env, uint64_t seed, int has_seed, float* obs, char* error, size_t error_size);
  /* One step: writes obs_dim floats to obs, the reward, and *terminated (0 or 1). */
  int (*step)(void* env, const float* action, float* obs, double* reward, int* terminated,
              char* error, size_t error_size);
  void (*destroy)(void* env);
} metapg_plugin_env;

typedef uint32_t (*metapg_plugin_abi_version_fn)(void);
typedef const metapg_plugin_env* (*metapg_plugin_find_fn)(const char* name);

#ifdef __cplusplus
}
#endif

#endif /* METAPG_ENV_PLUGIN_ABI_H_ */
