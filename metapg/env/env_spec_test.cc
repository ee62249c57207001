#include "metapg/env/env_spec.h"

#include <gtest/gtest.h>

#include "metapg/core/error.h"
#include "metapg/env/registry.h"

namespace metapg {
namespace {

EnvSpec TwoParamSpec() {
  EnvSpec spec;
  spec.name = "toy";
  spec.params = {
      {.name = "a", .default_value = 1, .min_value = 0, .max_value = 2, .description = ""},
      {.name = "b", .default_value = 5, .min_value = 1, .max_value = 10, .description = ""}};
  return spec;
}

TEST(EnvSpecTest, ResolveFillsDefaults) {
  const EnvParams p = ResolveParams(TwoParamSpec(), {{"b", 2.5}});
  EXPECT_EQ(p.at("a"), 1.0);
  EXPECT_EQ(p.at("b"), 2.5);
  EXPECT_EQ(p.size(), 2u);
}

TEST(EnvSpecTest, UnknownParamIsAnInputErrorNamingIt) {
  try {
    ResolveParams(TwoParamSpec(), {{"c", 1.0}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'c'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a, b"), std::string::npos) << e.what();
  }
}

TEST(EnvSpecTest, OutOfRangeOrNanValueIsAnInputError) {
  EXPECT_THROW(ResolveParams(TwoParamSpec(), {{"a", 3.0}}), InputError);
  EXPECT_THROW(ResolveParams(TwoParamSpec(), {{"b", 0.5}}), InputError);
  EXPECT_THROW(ResolveParams(TwoParamSpec(), {{"a", std::nan("")}}), InputError);
}

TEST(RegistryTest, UnknownEnvironmentIsAnInputErrorListingTheKnownOnes) {
  try {
    MakeBatchedEnv("cartpol", {Seeded(0)});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pendulum"), std::string::npos) << e.what();
  }
}

TEST(RegistryTest, RejectsEmptyBatchAndNegativeEpisodeLength) {
  EXPECT_THROW(MakeBatchedEnv("pendulum", {}), InputError);
  EXPECT_THROW(MakeBatchedEnv("pendulum", {Seeded(0)}, {.episode_length = -1}), InputError);
}

TEST(RegistryTest, NamesAreUnique) {
  const auto names = RegisteredEnvNames();
  for (size_t i = 0; i < names.size(); ++i) {
    for (size_t j = i + 1; j < names.size(); ++j) EXPECT_NE(names[i], names[j]);
  }
}

}  // namespace
}  // namespace metapg
