#pragma once

// The name of an environment that comes from outside metapg, parsed:
//
//   plugin:PATH.so[:NAME] [KEY=VALUE ...]    a compiled plugin (plugin_abi.h)
//   python:MODULE:FACTORY [KEY=VALUE ...]    a Python object with Gymnasium's interface
//
// The whole string is the environment's name everywhere (config, store, report), so the
// keyword arguments are part of the task's identity. Each KEY=VALUE is one of:
//
//   mass=1.5                  a number: a parameter held at that value
//   mass=0.5,*1,2,4           numbers with one marked by '*': a generalizability sweep over
//                             the values, trained at the marked one
//   mode=hard                 (python) any other text: passed to the factory as a str
//   return_bounds=-2000,0     the fitness bounds: episode returns clipped to [lo, hi]
//   episode_length=200        (python) the time limit, when the env has no
//                             spec.max_episode_steps
//   sys_path=DIR[,DIR]        (python) folders put in front of sys.path
//   terminates=0              (python) the task never ends before its time limit (default 1:
//                             a Gymnasium env may; a task that cannot is offered no done_t)
//
// Errors are one-line InputErrors naming the name and the token.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "metapg/env/env_spec.h"

namespace metapg {

struct EnvKeyword {
  std::string key;
  // the text as written, for messages and for a string keyword
  std::string text;
  bool is_number = false;
  // written without a '.' or an exponent: a Python keyword gets an int
  bool is_integer = false;
  // a number: its value(s); a sweep has more than one
  std::vector<double> values;
  // the training value's index in values (0 for a single number)
  int train_index = 0;

  bool is_sweep() const { return values.size() > 1; }
  double train_value() const { return values.at(train_index); }
};

struct EnvSourceName {
  enum class Kind { kBuiltin, kPlugin, kPython };
  Kind kind = Kind::kBuiltin;
  // plugin: the library's path; python: the module
  std::string location;
  // plugin: the environment's name inside the library ("" for its default); python: the
  // factory
  std::string entry;
  // the parameters and strings, in the order written
  std::vector<EnvKeyword> keywords;
  std::optional<ReturnBounds> return_bounds;
  int episode_length = 0;  // 0: not given
  std::vector<std::string> sys_path;
  bool can_terminate = true;
};

// True for a name that starts with "plugin:" or "python:".
bool IsSourceName(std::string_view name);

// Parses a plugin: or python: name; a built-in name gives Kind::kBuiltin and nothing else.
EnvSourceName ParseEnvSourceName(std::string_view name);

}  // namespace metapg
