#pragma once

// What the Python bridge (python_env.cc) needs of CPython, apart from the environment itself:
// the interpreter's start, one-line messages from exceptions, numbers out of Python values,
// and Gymnasium's spaces read through their attributes (a Box's shape, low and high; a
// Discrete's n and start), so that no gymnasium or numpy is needed. Call with the GIL held
// (except StartPython).

#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

namespace metapg {

// Starts the embedded interpreter once per process, without its signal handlers, and hands
// the GIL back.
void StartPython();

// The traceback's last line ("ValueError: message").
std::string LastLine(const pybind11::error_already_set& e);

// repr(object), or "?" when that raises.
std::string Repr(pybind11::handle object);

// Appends the floats of a number, a buffer with tolist() (numpy) or a nested sequence; false
// for anything else.
bool Flatten(pybind11::handle value, std::vector<double>& out);

// The number of values a space's shape holds; -1 when it has none.
int ShapeSize(pybind11::handle space);

struct Spaces {
  int obs_dim = 0;
  int action_dim = 0;
  int num_actions = 0;  // discrete: n
  int64_t action_start = 0;
  std::vector<double> low, high;
};

// Reads env.observation_space and env.action_space; InputError (prefixed with `where`) for a
// space metapg cannot use.
Spaces ReadSpaces(pybind11::handle env, const std::string& where);

// Copies exactly `dim` numbers of `value` to obs; otherwise false with `error` set.
bool ReadObservation(pybind11::handle value, int dim, float* obs, std::vector<double>& scratch,
                     std::string& error);

// env.spec.max_episode_steps, as gymnasium.make sets it; 0 when there is none.
int MaxEpisodeSteps(pybind11::handle env);

}  // namespace metapg
