#include "metapg/env/python_values.h"

#include <pybind11/embed.h>

#include <cmath>
#include <mutex>

#include "metapg/core/error.h"

namespace py = pybind11;

namespace metapg {

void StartPython() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (Py_IsInitialized()) return;
    // no signal handlers: SIGINT and SIGTERM stay metapg's (a worker gives its job back).
    py::initialize_interpreter(/*init_signal_handlers=*/false);
    // no __pycache__ beside the user's module: workers of a cluster share its folder.
    py::module_::import("sys").attr("dont_write_bytecode") = true;
    // hand the GIL back; every use below takes it with gil_scoped_acquire.
    PyEval_SaveThread();
  });
}

std::string LastLine(const py::error_already_set& e) {
  std::string text = e.what();
  const size_t newline = text.find('\n');
  return newline == std::string::npos ? text : text.substr(0, newline);
}

std::string Repr(py::handle object) {
  try {
    return py::str(py::repr(object)).cast<std::string>();
  } catch (const py::error_already_set&) {
    return "?";
  }
}

bool Flatten(py::handle value, std::vector<double>& out) {
  if (PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr()) || PyBool_Check(value.ptr())) {
    out.push_back(py::cast<double>(value));
    return true;
  }
  if (py::hasattr(value, "tolist")) return Flatten(value.attr("tolist")(), out);
  if (py::isinstance<py::str>(value) || !py::isinstance<py::sequence>(value)) {
    if (py::hasattr(value, "__float__")) {
      out.push_back(py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(value))));
      return true;
    }
    return false;
  }
  for (py::handle item : py::reinterpret_borrow<py::sequence>(value)) {
    if (!Flatten(item, out)) return false;
  }
  return true;
}

int ShapeSize(py::handle space) {
  if (!py::hasattr(space, "shape") || space.attr("shape").is_none()) return -1;
  int size = 1;
  for (py::handle d : space.attr("shape")) size *= py::cast<int>(d);
  return size;
}

Spaces ReadSpaces(py::handle env, const std::string& where) {
  Spaces s;
  if (!py::hasattr(env, "observation_space") || !py::hasattr(env, "action_space")) {
    throw InputError(where + ": the environment has no observation_space or action_space");
  }
  py::object obs_space = env.attr("observation_space");
  s.obs_dim = ShapeSize(obs_space);
  if (s.obs_dim < 1) {
    throw InputError(where + ": observation_space " + Repr(obs_space) +
                     " has no shape with at least one value (expected a Box)");
  }
  py::object act = env.attr("action_space");
  const int act_size = ShapeSize(act);
  // a Discrete has n and an empty shape (Gymnasium's: ()), or none
  const bool scalar =
      !py::hasattr(act, "shape") || act.attr("shape").is_none() || py::len(act.attr("shape")) == 0;
  if (py::hasattr(act, "n") && scalar) {
    s.num_actions = py::cast<int>(act.attr("n"));
    if (py::hasattr(act, "start")) s.action_start = py::cast<int64_t>(act.attr("start"));
    if (s.num_actions < 1) throw InputError(where + ": action_space.n must be at least 1");
    s.action_dim = 1;
    return s;
  }
  if (act_size < 1 || !py::hasattr(act, "low") || !py::hasattr(act, "high")) {
    throw InputError(where + ": action_space " + Repr(act) +
                     " is neither a Box (shape, low, high) nor a Discrete (n)");
  }
  s.action_dim = act_size;
  if (!Flatten(act.attr("low"), s.low) || !Flatten(act.attr("high"), s.high) ||
      static_cast<int>(s.low.size()) != act_size || static_cast<int>(s.high.size()) != act_size) {
    throw InputError(where + ": action_space low and high must hold " + std::to_string(act_size) +
                     " numbers each");
  }
  for (int k = 0; k < act_size; ++k) {
    if (!std::isfinite(s.low[k]) || !std::isfinite(s.high[k]) || !(s.low[k] < s.high[k])) {
      throw InputError(where + ": action_space bounds must be finite with low < high (component " +
                       std::to_string(k) + ": [" + std::to_string(s.low[k]) + ", " +
                       std::to_string(s.high[k]) + "])");
    }
  }
  return s;
}

bool ReadObservation(py::handle value, int dim, float* obs, std::vector<double>& scratch,
                     std::string& error) {
  scratch.clear();
  if (!Flatten(value, scratch)) {
    error = "the observation " + Repr(value) + " is not numbers";
    return false;
  }
  if (static_cast<int>(scratch.size()) != dim) {
    error = "the observation has " + std::to_string(scratch.size()) + " values, its space " +
            std::to_string(dim);
    return false;
  }
  for (int k = 0; k < dim; ++k) obs[k] = static_cast<float>(scratch[k]);
  return true;
}

int MaxEpisodeSteps(py::handle env) {
  if (!py::hasattr(env, "spec") || env.attr("spec").is_none()) return 0;
  py::object spec = env.attr("spec");
  if (!py::hasattr(spec, "max_episode_steps") || spec.attr("max_episode_steps").is_none()) return 0;
  return py::cast<int>(spec.attr("max_episode_steps"));
}

}  // namespace metapg
