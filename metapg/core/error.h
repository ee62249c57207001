#pragma once

// Errors for bad user input (a malformed graph file, an unknown config key) and for broken
// internal invariants. Both carry one line of text meant for the person running metapg.

#include <stdexcept>
#include <string>

namespace metapg {

// Bad input from a user: the message names the file, field or node and what was expected.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// A broken invariant inside metapg: a bug, never the user's fault.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

}  // namespace metapg
