#pragma once

// What the config tests assert of a refused experiment file: one line naming the file
// (parsed as "bad.toml"), the line and the key, and what was expected.

#include <gtest/gtest.h>

#include <string>

#include "metapg/config/experiment_config.h"
#include "metapg/core/error.h"

namespace metapg {

// The InputError's message for `text` parsed as bad.toml, or "(no error)".
inline std::string ConfigErrorOf(const std::string& text) {
  try {
    ParseExperimentConfig(text, "bad.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

inline void ExpectConfigError(const std::string& text, int line, const std::string& key,
                              const std::string& expected = "") {
  const std::string message = ConfigErrorOf(text);
  SCOPED_TRACE(text);
  EXPECT_NE(message.find("bad.toml:" + std::to_string(line) + ":"), std::string::npos) << message;
  EXPECT_NE(message.find(key), std::string::npos) << message;
  EXPECT_NE(message.find(expected), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

}  // namespace metapg
