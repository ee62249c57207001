// LoadPythonSource: an environment from a Python object with Gymnasium's interface, run in a
// CPython embedded in this process (pybind11). The interpreter starts on first use and is
// never finalized (threads may still hold environments at exit); the GIL is taken around each
// batch, so seeds trained side by side in one process take turns in Python.

#include <pybind11/embed.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>

#include "metapg/core/error.h"
#include "metapg/env/env_source.h"
#include "metapg/env/external_env.h"
#include "metapg/env/python_values.h"

namespace py = pybind11;

namespace metapg {
namespace {

struct PythonTask {
  py::object factory;
  py::dict constants;  // the string keywords
  std::vector<EnvKeyword> numbers;
  Spaces spaces;
  std::string factory_name;
};

py::object Create(const PythonTask& task, const EnvParams& params) {
  py::dict kwargs = py::dict(task.constants);
  for (const EnvKeyword& k : task.numbers) {
    const double value = params.at(k.key);
    // written as whole numbers and whole now: an int (a count, a size); otherwise a float
    if (k.is_integer && value == std::floor(value) && std::abs(value) < 9e15) {
      kwargs[py::str(k.key)] = py::int_(static_cast<long long>(value));
    } else {
      kwargs[py::str(k.key)] = py::float_(value);
    }
  }
  return task.factory(**kwargs);
}

class PythonEnv final : public ExternalEnv {
 public:
  PythonEnv(std::shared_ptr<const PythonTask> task, EnvSpec spec,
            std::vector<EnvInstanceConfig> instances, int episode_length)
      : ExternalEnv(std::move(spec), std::move(instances), episode_length), task_(std::move(task)) {
    py::gil_scoped_acquire gil;
    envs_.reserve(num_instances());
    for (int i = 0; i < num_instances(); ++i) {
      try {
        envs_.push_back(Create(*task_, params(i)));
      } catch (const py::error_already_set& e) {
        const std::string message = "env '" + this->spec().name + "': " + task_->factory_name +
                                    " with " + ParamsToString(params(i)) +
                                    " failed: " + LastLine(e);
        // the objects made so far go while the GIL is held, not when the members unwind
        envs_.clear();
        throw InputError(message);
      }
    }
  }

  ~PythonEnv() override {
    py::gil_scoped_acquire gil;
    envs_.clear();
    task_.reset();
  }

  void Reset(int instance, float* obs) override {
    py::gil_scoped_acquire gil;
    ExternalEnv::Reset(instance, obs);
  }

  void Step(const float* actions, const StepOutput& out) override {
    py::gil_scoped_acquire gil;
    ExternalEnv::Step(actions, out);
  }

 protected:
  bool ResetInstance(int instance, uint64_t seed, bool has_seed, float* obs,
                     std::string& error) override {
    try {
      py::object result = has_seed ? envs_[instance].attr("reset")(py::arg("seed") = seed)
                                   : envs_[instance].attr("reset")();
      // (obs, info) as Gymnasium returns; a bare observation as older Gym did.
      py::object observation = py::isinstance<py::tuple>(result) && py::len(result) == 2
                                   ? py::reinterpret_borrow<py::object>(result[py::int_(0)])
                                   : result;
      return ReadObservation(observation, obs_dim(), obs, scratch_, error);
    } catch (const py::error_already_set& e) {
      error = LastLine(e);
      return false;
    }
  }

  bool StepInstance(int instance, const float* action, float* obs, double& reward, bool& terminated,
                    std::string& error) override {
    try {
      py::object a;
      const Spaces& s = task_->spaces;
      if (s.num_actions > 0) {
        a = py::int_(static_cast<int64_t>(action[0]) + s.action_start);
      } else {
        py::list values(action_dim());
        for (int k = 0; k < action_dim(); ++k) {
          // [-1, 1] onto [low, high] about the centre: a symmetric box gives a * high exactly.
          const double centre = 0.5 * (s.low[k] + s.high[k]), half = 0.5 * (s.high[k] - s.low[k]);
          values[k] = py::float_(centre + static_cast<double>(action[k]) * half);
        }
        a = std::move(values);
      }
      py::object result = envs_[instance].attr("step")(a);
      if (!py::isinstance<py::tuple>(result) || py::len(result) != 5) {
        error = "step returned " + Repr(result).substr(0, 80) +
                ", expected (obs, reward, terminated, truncated, info)";
        return false;
      }
      py::tuple t = py::reinterpret_borrow<py::tuple>(result);
      if (!ReadObservation(t[0], obs_dim(), obs, scratch_, error)) return false;
      reward = py::cast<double>(py::float_(t[1]));
      terminated = py::cast<bool>(py::bool_(t[2]));
      const bool truncated = py::cast<bool>(py::bool_(t[3]));
      if (truncated && !terminated && elapsed_steps(instance) + 1 < episode_length()) {
        error = "the env truncated its episode at step " +
                std::to_string(elapsed_steps(instance) + 1) + ", before metapg's limit of " +
                std::to_string(episode_length()) + ": give episode_length=N in the name";
        return false;
      }
      return true;
    } catch (const py::error_already_set& e) {
      error = LastLine(e);
      return false;
    }
  }

 private:
  std::shared_ptr<const PythonTask> task_;
  std::vector<py::object> envs_;
  std::vector<double> scratch_;
};

class PythonSource final : public EnvSource {
 public:
  PythonSource(std::string_view name, const EnvSourceName& parsed) {
    const std::string where = "env '" + std::string(name) + "'";
    StartPython();
    py::gil_scoped_acquire gil;
    auto task = std::make_shared<PythonTask>();
    task->factory_name = parsed.location + ":" + parsed.entry;
    py::object probe;
    try {
      py::list sys_path = py::module_::import("sys").attr("path");
      for (size_t i = parsed.sys_path.size(); i-- > 0;) {
        const std::string dir = std::filesystem::absolute(parsed.sys_path[i]).string();
        if (!std::filesystem::is_directory(dir)) {
          throw InputError(where + ": sys_path folder '" + parsed.sys_path[i] + "' does not exist");
        }
        sys_path.insert(0, py::str(dir));
      }
      py::module_ module;
      try {
        module = py::module_::import(parsed.location.c_str());
      } catch (const py::error_already_set& e) {
        throw InputError(where + ": cannot import module '" + parsed.location + "': " +
                         LastLine(e) + " (sys.path: sys_path=DIR in the name, or PYTHONPATH)");
      }
      if (!py::hasattr(module, parsed.entry.c_str())) {
        throw InputError(where + ": module '" + parsed.location + "' has no attribute '" +
                         parsed.entry + "'");
      }
      task->factory = module.attr(parsed.entry.c_str());
      EnvSourceName numeric = parsed;
      numeric.keywords.clear();
      for (const EnvKeyword& k : parsed.keywords) {
        if (k.is_number) {
          task->numbers.push_back(k);
          numeric.keywords.push_back(k);
        } else {
          task->constants[py::str(k.key)] = py::str(k.text);
        }
      }
      EnvParams train;
      for (const EnvKeyword& k : task->numbers) train[k.key] = k.train_value();
      try {
        probe = Create(*task, train);
      } catch (const py::error_already_set& e) {
        throw InputError(where + ": " + task->factory_name + "(" + ParamsToString(train) +
                         ") failed: " + LastLine(e));
      }
      task->spaces = ReadSpaces(probe, where);
      EnvSpec spec = BuildSpec(std::string(name), parsed, *task, probe, where);
      PerturbationFamily family;
      ApplyKeywords(numeric, spec, family);
      // every swept value must make an environment now, not in the middle of a run.
      for (const ParamSweep& sweep : family.sweeps) {
        for (const EnvParams& params : SweepConfigs(spec, family, sweep)) {
          try {
            Create(*task, params);
          } catch (const py::error_already_set& e) {
            throw InputError(where + ": " + task->factory_name + "(" + ParamsToString(params) +
                             ") failed: " + LastLine(e));
          }
        }
      }
      registration_.spec = std::move(spec);
      registration_.family = std::move(family);
    } catch (const py::error_already_set& e) {
      throw InputError(where + ": " + LastLine(e));
    } catch (const py::cast_error& e) {
      // a space or an attribute of the wrong type (a shape that is not ints, ...)
      throw InputError(where + ": " + e.what());
    }
    task_ = std::move(task);
  }

  ~PythonSource() override {
    py::gil_scoped_acquire gil;
    task_.reset();
  }

  std::unique_ptr<BatchedEnv> Make(const EnvSpec& spec, std::vector<EnvInstanceConfig> instances,
                                   int episode_length) const override {
    return std::make_unique<PythonEnv>(task_, spec, std::move(instances), episode_length);
  }

 private:
  static EnvSpec BuildSpec(std::string name, const EnvSourceName& parsed, const PythonTask& task,
                           py::handle probe, const std::string& where) {
    EnvSpec spec;
    spec.name = std::move(name);
    spec.description = "Python " + task.factory_name;
    spec.obs_dim = task.spaces.obs_dim;
    spec.action_dim = task.spaces.action_dim;
    spec.num_actions = task.spaces.num_actions;
    spec.action_space =
        task.spaces.num_actions > 0 ? ActionSpace::kDiscrete : ActionSpace::kContinuous;
    spec.can_terminate = parsed.can_terminate;
    spec.episode_length =
        parsed.episode_length > 0 ? parsed.episode_length : MaxEpisodeSteps(probe);
    if (spec.episode_length < 1) {
      throw InputError(where +
                       ": no time limit: the env has no spec.max_episode_steps; give "
                       "episode_length=N in the name");
    }
    // seconds a step: MuJoCo and Pendulum envs call it dt, CartPole tau; 0 when unknown (it
    // is only shown).
    for (const char* attribute : {"dt", "tau"}) {
      if (spec.control_timestep > 0 || !py::hasattr(probe, attribute)) continue;
      try {
        spec.control_timestep = py::cast<double>(py::float_(probe.attr(attribute)));
      } catch (const py::error_already_set&) {
      }
    }
    constexpr double kInf = std::numeric_limits<double>::infinity();
    spec.reward_range = {.min = -kInf, .max = kInf};
    if (py::hasattr(probe, "reward_range")) {
      std::vector<double> range;
      if (Flatten(probe.attr("reward_range"), range) && range.size() == 2) {
        spec.reward_range = {.min = range[0], .max = range[1]};
      }
    }
    if (parsed.return_bounds) {
      spec.return_bounds = *parsed.return_bounds;
    } else if (std::isfinite(spec.reward_range.min) && std::isfinite(spec.reward_range.max) &&
               spec.reward_range.min < spec.reward_range.max) {
      spec.return_bounds = {.min = spec.reward_range.min * spec.episode_length,
                            .max = spec.reward_range.max * spec.episode_length};
    } else {
      throw InputError(where + ": no fitness bounds: reward_range " +
                       (py::hasattr(probe, "reward_range") ? Repr(probe.attr("reward_range"))
                                                           : std::string("is missing")) +
                       " is not finite; give return_bounds=LO,HI in the name");
    }
    for (const EnvKeyword& k : task.numbers) {
      spec.params.push_back({.name = k.key,
                             .default_value = k.train_value(),
                             .min_value = -std::numeric_limits<double>::max(),
                             .max_value = std::numeric_limits<double>::max(),
                             .description = "keyword argument of " + task.factory_name});
    }
    return spec;
  }

  std::shared_ptr<const PythonTask> task_;
};

}  // namespace

std::unique_ptr<EnvSource> LoadPythonSource(std::string_view name, const EnvSourceName& parsed) {
  return std::make_unique<PythonSource>(name, parsed);
}

}  // namespace metapg
