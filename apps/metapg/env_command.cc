// metapg env list [NAME ...]
// metapg env rollout NAME [--param KEY=VALUE ...] [--policy zero|random] [--episodes N]
//   [--seed N] [--episode-length N]

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/metapg/commands.h"
#include "metapg/core/error.h"
#include "metapg/core/rng.h"
#include "metapg/env/registry.h"

namespace metapg::cli {
namespace {

struct RolloutOptions {
  std::string name;
  std::vector<std::string> params;
  std::string policy = "zero";
  int episodes = 1;
  uint64_t seed = 0;
  int episode_length = 0;
};

void PrintEntry(const EnvRegistration& entry) {
  const EnvSpec& s = entry.spec;
  std::printf("%s\n  %s\n", s.name.c_str(), s.description.c_str());
  const std::string actions = s.action_space == ActionSpace::kDiscrete
                                  ? "discrete " + std::to_string(s.num_actions)
                                  : "continuous " + std::to_string(s.action_dim);
  std::printf("  obs %d, actions %s, %d steps of %g s, %s, returns [%g, %g]\n", s.obs_dim,
              actions.c_str(), s.episode_length, s.control_timestep,
              s.can_terminate ? "terminates" : "never terminates", s.return_bounds.min,
              s.return_bounds.max);
  for (const ParamSpec& p : s.params) {
    std::printf("  param %s = %g (accepted [%g, %g]): %s\n", p.name.c_str(), p.default_value,
                p.min_value, p.max_value, p.description.c_str());
  }
  for (const ParamSweep& sweep : entry.family.sweeps) {
    std::printf("  sweep %s over %s: %zu values from %g to %g\n", sweep.name.c_str(),
                sweep.param.c_str(), sweep.values.size(), sweep.values.front(),
                sweep.values.back());
  }
}

// Every registered environment, or the named ones: a plugin: or python: name shows what
// metapg read from the task.
void PrintList(const std::vector<std::string>& names) {
  if (names.empty()) {
    for (const EnvRegistration& entry : EnvRegistry()) PrintEntry(entry);
  }
  for (const std::string& name : names) PrintEntry(FindEnv(name));
}

EnvParams ParseParams(const std::vector<std::string>& items) {
  EnvParams params;
  for (const std::string& item : items) {
    const size_t eq = item.find('=');
    size_t used = 0;
    double value = 0.0;
    bool ok = eq != std::string::npos && eq > 0;
    if (ok) {
      try {
        value = std::stod(item.substr(eq + 1), &used);
      } catch (const std::exception&) {
        ok = false;
      }
      ok = ok && used == item.size() - eq - 1;
    }
    if (!ok) throw InputError("--param '" + item + "': expected KEY=VALUE with a number");
    params[item.substr(0, eq)] = value;
  }
  return params;
}

void RunRollout(const RolloutOptions& options) {
  if (options.episodes < 1) throw InputError("--episodes: expected at least 1");
  const EnvParams params = ParseParams(options.params);
  std::vector<EnvInstanceConfig> instances;
  for (int i = 0; i < options.episodes; ++i) {
    instances.push_back(Seeded(DeriveSeed({options.seed, static_cast<uint64_t>(i)}), params));
  }
  // every episode is one instance of a batch stepped in lockstep, as evaluation runs them.
  auto env = MakeBatchedEnv(options.name, instances, {.episode_length = options.episode_length});
  const EnvSpec& spec = env->spec();
  const bool discrete = spec.action_space == ActionSpace::kDiscrete;
  const int n = env->num_instances();
  std::vector<float> obs(static_cast<size_t>(n) * env->obs_dim());
  // zero: action 0 of a discrete task, the middle of a continuous one's range.
  std::vector<float> actions(static_cast<size_t>(n) * env->action_dim(), 0.0f);
  std::vector<float> rewards(n);
  std::vector<uint8_t> faults(n), truncated(n), terminated(n), any_fault(n, 0);
  std::vector<double> returns(n, 0.0);
  // steps of each episode, counted up to its termination or the time limit.
  std::vector<int> lengths(n, 0);
  std::vector<bool> done(n, false);
  Rng policy_rng(DeriveSeed({options.seed, HashString("rollout policy")}));
  std::printf("%s %s, policy %s, %d episodes of at most %d steps\n", options.name.c_str(),
              ParamsToString(env->params(0)).c_str(), options.policy.c_str(), n,
              env->episode_length());
  const auto start = std::chrono::steady_clock::now();
  env->ResetAll(obs.data());
  long steps = 0;
  int running = n;
  for (int t = 0; t < env->episode_length() && running > 0; ++t) {
    if (options.policy == "random") {
      for (float& a : actions) {
        a = discrete ? static_cast<float>(policy_rng.UniformInt(spec.num_actions))
                     : static_cast<float>(policy_rng.Uniform(-1.0, 1.0));
      }
    }
    env->Step(actions.data(),
              {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()});
    steps += n;  // the throughput counts every instance stepped
    for (int i = 0; i < n; ++i) {
      if (!done[i]) {
        returns[i] += rewards[i];
        any_fault[i] |= faults[i];
        ++lengths[i];
        if (terminated[i]) {
          done[i] = true;
          --running;
        }
      }
      // the batch steps in lockstep: an instance whose episode terminated starts another
      // (again after each termination), whose steps are not counted.
      if (terminated[i]) env->Reset(i, obs.data() + static_cast<size_t>(i) * env->obs_dim());
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (int i = 0; i < n; ++i) {
    std::printf("episode %d: return %.3f  steps %d%s  faults %s\n", i, returns[i], lengths[i],
                done[i] ? " (terminated)" : "", DescribeFaults(any_fault[i]).c_str());
  }
  std::printf("%ld steps in %.3f s: %.0f steps/s\n", steps, seconds,
              static_cast<double>(steps) / seconds);
}

}  // namespace

void AddEnvCommand(CLI::App& app) {
  CLI::App* env = app.add_subcommand("env", "list the environments and roll them out");
  env->require_subcommand(1);
  CLI::App* list = env->add_subcommand("list", "names, dimensions, parameters and sweeps");
  auto names = std::make_shared<std::vector<std::string>>();
  list->add_option("names", *names,
                   "only these (also plugin:PATH.so[:NAME] and python:MODULE:FACTORY names)");
  list->callback([names] { PrintList(*names); });

  auto options = std::make_shared<RolloutOptions>();
  CLI::App* rollout =
      env->add_subcommand("rollout", "run episodes with a fixed policy; print returns, steps/s");
  rollout->add_option("name", options->name, "environment name (see 'metapg env list')")
      ->required();
  rollout->add_option("--param", options->params, "physical parameter, KEY=VALUE (repeatable)");
  rollout
      ->add_option("--policy", options->policy,
                   "zero (action 0 of a discrete task, 0 of a continuous one) or random "
                   "(uniform over the actions, or in [-1, 1])")
      ->check(CLI::IsMember({"zero", "random"}));
  rollout->add_option("--episodes", options->episodes, "episodes, stepped as one batch");
  rollout->add_option("--seed", options->seed, "seed of the initial states and the policy");
  rollout->add_option("--episode-length", options->episode_length,
                      "steps per episode (default: the environment's)");
  rollout->callback([options] { RunRollout(*options); });
}

}  // namespace metapg::cli
