#include "metapg/env/perturbation.h"

#include <gtest/gtest.h>

#include <string>

#include "metapg/core/error.h"
#include "metapg/env/perturbation_toml.h"
#include "metapg/env/registry.h"

namespace metapg {
namespace {

TEST(PerturbationTest, LogSymmetricSweepPairsEachFactorWithItsReciprocal) {
  const std::vector<double> v = LogSymmetricSweep(0.5, {1.5, 2.0, 4.0});
  const std::vector<double> expected = {0.5 / 4, 0.5 / 2, 0.5 / 1.5, 0.5, 0.75, 1.0, 2.0};
  EXPECT_EQ(v, expected);
  for (size_t k = 0; k < v.size(); ++k) {
    EXPECT_NEAR(v[k] * v[v.size() - 1 - k], 0.25, 1e-15) << k;  // geometric mean = center
  }
}

TEST(PerturbationTest, TenthsAreExactQuotients) {
  const std::vector<double> v = Tenths(1, 30);
  ASSERT_EQ(v.size(), 30u);
  for (int k = 1; k <= 30; ++k) EXPECT_EQ(v[k - 1], k / 10.0);
  // accumulating 0.1 three times gives 0.30000000000000004, not 3/10.
  EXPECT_EQ(v[2], 0.3);
}

toml::table Parse(std::string_view text) { return toml::parse(text); }

std::string ErrorOf(std::string_view text) {
  const toml::table config = Parse(text);
  const EnvRegistration& pendulum = FindEnv("pendulum");
  try {
    PerturbationFamilyFromToml(*config["env"].as_table(), pendulum.spec, pendulum.family);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PerturbationTomlTest, ReadsUserSweepsAndTrainValues) {
  const toml::table config = Parse(R"(
    [env]
    name = "pendulum"
    [env.train]
    mass = 2
    [env.sweep.heavy]
    param = "mass"
    values = [1, 2.5, 4]
  )");
  const EnvRegistration& pendulum = FindEnv("pendulum");
  const PerturbationFamily family =
      PerturbationFamilyFromToml(*config["env"].as_table(), pendulum.spec, pendulum.family);
  EXPECT_EQ(family.train.at("mass"), 2.0);
  ASSERT_EQ(family.sweeps.size(), 1u);
  EXPECT_EQ(family.sweeps[0].name, "heavy");
  EXPECT_EQ(family.sweeps[0].param, "mass");
  EXPECT_EQ(family.sweeps[0].values, (std::vector<double>{1, 2.5, 4}));
  const auto configs = SweepConfigs(pendulum.spec, family, family.sweeps[0]);
  ASSERT_EQ(configs.size(), 3u);
  EXPECT_EQ(configs[1].at("mass"), 2.5);
  EXPECT_EQ(configs[1].at("length"), 1.0);
}

TEST(PerturbationTomlTest, NoSweepTableKeepsTheRegisteredSweeps) {
  const toml::table config = Parse("[env]\nname = \"pendulum\"\n");
  const EnvRegistration& pendulum = FindEnv("pendulum");
  const PerturbationFamily family =
      PerturbationFamilyFromToml(*config["env"].as_table(), pendulum.spec, pendulum.family);
  EXPECT_EQ(family.sweeps.size(), 2u);
}

TEST(PerturbationTomlTest, ErrorsNameTheKey) {
  EXPECT_NE(ErrorOf("[env.sweep.s]\nparam = \"mas\"\nvalues = [1]\n").find("env.sweep.s.param"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[env.sweep.s]\nvalues = [1]\n").find("env.sweep.s.param"), std::string::npos);
  EXPECT_NE(ErrorOf("[env.sweep.s]\nparam = \"mass\"\nvalues = []\n").find("env.sweep.s.values"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[env.sweep.s]\nparam = \"mass\"\nvalues = [1, \"x\"]\n")
                .find("env.sweep.s.values[1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[env.sweep.s]\nparam = \"mass\"\nvalues = [1]\nvalue = 2\n")
                .find("env.sweep.s.value"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[env.train]\nmasss = 1.0\n").find("env.train.masss"), std::string::npos);
  // out of range: the parameter's accepted range is checked too.
  EXPECT_NE(ErrorOf("[env.sweep.s]\nparam = \"mass\"\nvalues = [-1]\n").find("mass"),
            std::string::npos);
}

TEST(PerturbationTomlTest, ReturnBoundsOverride) {
  const toml::table config = Parse("[env]\nreturn_min = -1500\n");
  const ReturnBounds b = ReturnBoundsFromToml(*config["env"].as_table(), FindEnv("pendulum").spec);
  EXPECT_EQ(b.min, -1500.0);
  EXPECT_EQ(b.max, 0.0);
  const toml::table bad = Parse("[env]\nreturn_min = 5\n");
  EXPECT_THROW(ReturnBoundsFromToml(*bad["env"].as_table(), FindEnv("pendulum").spec), InputError);
}

}  // namespace
}  // namespace metapg
