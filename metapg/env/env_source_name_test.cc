#include "metapg/env/env_source_name.h"

#include <gtest/gtest.h>

#include "metapg/core/error.h"

namespace metapg {
namespace {

TEST(EnvSourceNameTest, BuiltinNamesAreNotSources) {
  EXPECT_FALSE(IsSourceName("pendulum"));
  EXPECT_EQ(ParseEnvSourceName("pendulum").kind, EnvSourceName::Kind::kBuiltin);
}

TEST(EnvSourceNameTest, PluginPathAndName) {
  EnvSourceName a = ParseEnvSourceName("plugin:build/examples/p.so");
  EXPECT_EQ(a.kind, EnvSourceName::Kind::kPlugin);
  EXPECT_EQ(a.location, "build/examples/p.so");
  EXPECT_EQ(a.entry, "");
  EnvSourceName b = ParseEnvSourceName("plugin:/x/p.so:pendulum mass=2");
  EXPECT_EQ(b.location, "/x/p.so");
  EXPECT_EQ(b.entry, "pendulum");
  ASSERT_EQ(b.keywords.size(), 1u);
  EXPECT_EQ(b.keywords[0].train_value(), 2.0);
  EXPECT_FALSE(b.keywords[0].is_sweep());
}

TEST(EnvSourceNameTest, PythonKeywordsSweepsAndSettings) {
  EnvSourceName p = ParseEnvSourceName(
      "python:my.pkg:make g=10 mass=0.5,*1,2 mode=hard return_bounds=-2000,0 "
      "episode_length=200 sys_path=examples/a,b terminates=0");
  EXPECT_EQ(p.kind, EnvSourceName::Kind::kPython);
  EXPECT_EQ(p.location, "my.pkg");
  EXPECT_EQ(p.entry, "make");
  ASSERT_EQ(p.keywords.size(), 3u);
  EXPECT_TRUE(p.keywords[0].is_integer);
  EXPECT_EQ(p.keywords[1].values, (std::vector<double>{0.5, 1, 2}));
  EXPECT_EQ(p.keywords[1].train_index, 1);
  EXPECT_FALSE(p.keywords[1].is_integer);
  EXPECT_FALSE(p.keywords[2].is_number);
  EXPECT_EQ(p.keywords[2].text, "hard");
  ASSERT_TRUE(p.return_bounds.has_value());
  EXPECT_EQ(p.return_bounds->min, -2000.0);
  EXPECT_EQ(p.episode_length, 200);
  EXPECT_EQ(p.sys_path, (std::vector<std::string>{"examples/a", "b"}));
  EXPECT_FALSE(p.can_terminate);
  EXPECT_TRUE(ParseEnvSourceName("python:m:f").can_terminate);
}

TEST(EnvSourceNameTest, BadNamesAreOneLineErrors) {
  for (const char* bad :
       {"python:nofactory", "python::f", "python:m:", "plugin:", "python:m:f mass",
        "python:m:f mass=0.5,1,2", "python:m:f mass=*1,*2", "python:m:f mass=1,x",
        "python:m:f return_bounds=0", "python:m:f return_bounds=1,0",
        "python:m:f episode_length=0.5", "python:m:f g=1 g=2", "plugin:p.so mode=hard",
        "python:m:f terminates=yes"}) {
    try {
      ParseEnvSourceName(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_NE(message.find(bad), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace metapg
