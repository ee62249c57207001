// LoadPluginSource: an environment from a shared library over the C ABI of plugin_abi.h.

#include <dlfcn.h>

#include <filesystem>

#include "metapg/core/error.h"
#include "metapg/env/env_source.h"
#include "metapg/env/external_env.h"
#include "metapg/env/plugin_abi.h"

namespace metapg {
namespace {

constexpr size_t kErrorSize = 512;

std::string ErrorText(const char* buffer) {
  std::string text(buffer);
  if (text.empty()) return "failed (the plugin gave no message)";
  // one line: a plugin's multi-line message is cut at its first newline.
  const size_t newline = text.find('\n');
  return newline == std::string::npos ? text : text.substr(0, newline);
}

class PluginEnv final : public ExternalEnv {
 public:
  PluginEnv(const metapg_plugin_env* api, EnvSpec spec, std::vector<EnvInstanceConfig> instances,
            int episode_length)
      : ExternalEnv(std::move(spec), std::move(instances), episode_length), api_(api) {
    handles_.assign(num_instances(), nullptr);
    for (int i = 0; i < num_instances(); ++i) {
      std::vector<double> values;
      for (const ParamSpec& p : this->spec().params) values.push_back(params(i).at(p.name));
      char error[kErrorSize] = "";
      if (api_->create(values.data(), &handles_[i], error, kErrorSize) != 0 ||
          handles_[i] == nullptr) {
        // parameters were checked at load; a create that fails now is the plugin's own
        // limit, reported as the user's input with the values that caused it.
        throw InputError("env '" + this->spec().name + "': create with " +
                         ParamsToString(params(i)) + ": " + ErrorText(error));
      }
    }
  }

  ~PluginEnv() override {
    for (void* handle : handles_) {
      if (handle != nullptr) api_->destroy(handle);
    }
  }

 protected:
  bool ResetInstance(int instance, uint64_t seed, bool has_seed, float* obs,
                     std::string& error) override {
    char buffer[kErrorSize];
    buffer[0] = '\0';  // only the first byte: a step must not clear 512 bytes
    if (api_->reset(handles_[instance], seed, has_seed ? 1 : 0, obs, buffer, kErrorSize) == 0) {
      return true;
    }
    error = ErrorText(buffer);
    return false;
  }

  bool StepInstance(int instance, const float* action, float* obs, double& reward, bool& terminated,
                    std::string& error) override {
    char buffer[kErrorSize];
    buffer[0] = '\0';  // only the first byte: a step must not clear 512 bytes
    int done = 0;
    if (api_->step(handles_[instance], action, obs, &reward, &done, buffer, kErrorSize) == 0) {
      terminated = done != 0;
      return true;
    }
    error = ErrorText(buffer);
    return false;
  }

 private:
  const metapg_plugin_env* api_;
  std::vector<void*> handles_;
};

class PluginSource final : public EnvSource {
 public:
  PluginSource(std::string_view name, const EnvSourceName& parsed) {
    const std::string quoted = "env '" + std::string(name) + "'";
    const std::filesystem::path path = std::filesystem::absolute(parsed.location);
    const std::string file = "plugin '" + parsed.location + "'";
    if (!std::filesystem::is_regular_file(path)) {
      throw InputError(quoted + ": " + file + " does not exist or is not a file");
    }
    // RTLD_LOCAL: two plugins may define the same symbols. The library stays loaded for the
    // process's life, as the registry keeps what it loaded.
    void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) {
      const char* why = dlerror();
      throw InputError(quoted + ": cannot load " + file + ": " + (why ? why : "dlopen failed"));
    }
    auto version =
        reinterpret_cast<metapg_plugin_abi_version_fn>(dlsym(library, "metapg_plugin_abi_version"));
    auto lookup = reinterpret_cast<metapg_plugin_find_fn>(dlsym(library, "metapg_plugin_find"));
    if (version == nullptr || lookup == nullptr) {
      throw InputError(quoted + ": " + file + " does not export " +
                       (version == nullptr ? "metapg_plugin_abi_version" : "metapg_plugin_find") +
                       " (a plugin defines both, extern \"C\"; see metapg/env/plugin_abi.h)");
    }
    const uint32_t abi = version();
    if (abi != METAPG_PLUGIN_ABI_VERSION) {
      throw InputError(quoted + ": " + file + " was built for plugin ABI version " +
                       std::to_string(abi) + ", this metapg reads version " +
                       std::to_string(METAPG_PLUGIN_ABI_VERSION) +
                       ": rebuild it against this metapg's metapg/env/plugin_abi.h");
    }
    api_ = lookup(parsed.entry.c_str());
    if (api_ == nullptr) {
      throw InputError(quoted + ": " + file + " has no environment " +
                       (parsed.entry.empty() ? "by default (give plugin:PATH.so:NAME)"
                                             : "named '" + parsed.entry + "'"));
    }
    registration_.spec = SpecFromPlugin(std::string(name), quoted);
    for (const ParamSpec& p : registration_.spec.params) {
      registration_.family.train[p.name] = p.default_value;
    }
    for (int s = 0; s < api_->num_sweeps; ++s) {
      const metapg_plugin_sweep& sweep = api_->sweeps[s];
      if (sweep.name == nullptr || sweep.param == nullptr || sweep.values == nullptr ||
          sweep.num_values < 1) {
        throw InputError(quoted + ": sweep " + std::to_string(s) +
                         " needs a name, a param and at least one value");
      }
      registration_.family.sweeps.push_back(
          {.name = sweep.name,
           .param = sweep.param,
           .values = std::vector<double>(sweep.values, sweep.values + sweep.num_values)});
    }
    ApplyKeywords(parsed, registration_.spec, registration_.family);
    // a create that fails at the training values is a one-line error now, before any run.
    PluginEnv probe(api_, registration_.spec,
                    {Seeded(0, ResolveParams(registration_.spec, registration_.family.train))},
                    registration_.spec.episode_length);
  }

  std::unique_ptr<BatchedEnv> Make(const EnvSpec& spec, std::vector<EnvInstanceConfig> instances,
                                   int episode_length) const override {
    return std::make_unique<PluginEnv>(api_, spec, std::move(instances), episode_length);
  }

 private:
  EnvSpec SpecFromPlugin(std::string name, const std::string& quoted) const {
    const metapg_plugin_env& p = *api_;
    if (p.create == nullptr || p.reset == nullptr || p.step == nullptr || p.destroy == nullptr) {
      throw InputError(quoted + ": create, reset, step and destroy must all be set");
    }
    if (p.obs_dim < 1 || p.action_dim < 1 || p.episode_length < 1 || p.num_actions < 0 ||
        (p.num_actions > 0 && p.action_dim != 1) || p.num_params < 0 || p.num_sweeps < 0 ||
        (p.num_params > 0 && p.params == nullptr) || (p.num_sweeps > 0 && p.sweeps == nullptr)) {
      throw InputError(quoted +
                       ": expected obs_dim, action_dim, episode_length >= 1, num_actions >= 0 "
                       "(action_dim 1 when discrete) and arrays for the params and sweeps");
    }
    EnvSpec spec;
    spec.name = std::move(name);
    spec.description = p.description != nullptr ? p.description : "";
    spec.obs_dim = p.obs_dim;
    spec.action_dim = p.action_dim;
    spec.action_space = p.num_actions > 0 ? ActionSpace::kDiscrete : ActionSpace::kContinuous;
    spec.num_actions = p.num_actions;
    spec.episode_length = p.episode_length;
    spec.can_terminate = p.can_terminate != 0;
    spec.control_timestep = p.control_timestep;
    spec.return_bounds = {.min = p.return_min, .max = p.return_max};
    spec.reward_range = {.min = p.reward_min, .max = p.reward_max};
    for (int i = 0; i < p.num_params; ++i) {
      const metapg_plugin_param& param = p.params[i];
      if (param.name == nullptr || !(param.min_value <= param.default_value) ||
          !(param.default_value <= param.max_value)) {
        throw InputError(quoted + ": parameter " + std::to_string(i) +
                         " needs a name and min <= default <= max");
      }
      spec.params.push_back({.name = param.name,
                             .default_value = param.default_value,
                             .min_value = param.min_value,
                             .max_value = param.max_value,
                             .description = param.description ? param.description : ""});
    }
    return spec;
  }

  const metapg_plugin_env* api_ = nullptr;
};

}  // namespace

std::unique_ptr<EnvSource> LoadPluginSource(std::string_view name, const EnvSourceName& parsed) {
  return std::make_unique<PluginSource>(name, parsed);
}

}  // namespace metapg
