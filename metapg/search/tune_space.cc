#include "metapg/search/tune_space.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "metapg/config/setting_axis.h"
#include "metapg/config/toml_location.h"
#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"

namespace metapg {
namespace {

std::vector<int64_t> IntegerList(std::string_view source, const toml::table& table,
                                 std::string_view key, int64_t min, int64_t max) {
  const std::string field = "halving." + std::string(key);
  const toml::node* node = table.get(key);
  if (!node) FailAtToml(source, table.source(), field, "missing; expected an array of integers");
  const toml::array* array = node->as_array();
  if (!array || array->empty()) {
    FailAtToml(source, node->source(), field, "expected a non-empty array of integers");
  }
  std::vector<int64_t> out;
  for (const toml::node& item : *array) {
    const auto* i = item.as_integer();
    if (!i || i->get() < min || i->get() > max) {
      FailAtToml(source, item.source(), field,
                 "expected integers from " + std::to_string(min) + " to " + std::to_string(max) +
                     " (at most the full budget)");
    }
    out.push_back(i->get());
  }
  return out;
}

HalvingSchedule ParseHalving(std::string_view source, const toml::table& table,
                             const CandidateOptions& base) {
  for (const auto& [key, node] : table) {
    if (key != "episodes" && key != "seeds" && key != "keep") {
      FailAtToml(source, key.source(), "halving." + std::string(key.str()),
                 "unknown key; expected episodes, seeds or keep");
    }
  }
  if (base.train.trainer == TrainerFamily::kOnPolicy) {  // its budget is rollout.total_steps
    FailAtToml(source, table.source(), "halving",
               "the rungs are training episodes, and train.family = on_policy trains "
               "rollout.total_steps; leave [halving] out of an on-policy tune");
  }
  const std::vector<int64_t> episodes =
      IntegerList(source, table, "episodes", 1, base.train.training_episodes);
  const std::vector<int64_t> seeds =
      IntegerList(source, table, "seeds", 1, static_cast<int64_t>(base.seeds.size()));
  if (episodes.size() != seeds.size()) {
    FailAtToml(source, table.get("seeds")->source(), "halving.seeds",
               "expected one entry per rung of halving.episodes (" +
                   std::to_string(episodes.size()) + "), got " + std::to_string(seeds.size()));
  }
  HalvingSchedule halving;
  for (size_t i = 0; i < episodes.size(); ++i) {
    halving.rungs.push_back({static_cast<int>(episodes[i]), static_cast<int>(seeds[i])});
  }
  if (const toml::node* keep = table.get("keep")) {
    const std::optional<double> value = keep->value<double>();
    if (!value || !(*value > 0.0 && *value <= 1.0)) {
      FailAtToml(source, keep->source(), "halving.keep", "expected a fraction in (0, 1]");
    }
    halving.keep = *value;
  }
  return halving;
}

}  // namespace

namespace {

TuneSpace GridSpace(const std::vector<std::pair<std::string, std::vector<std::string>>>& grid) {
  TuneSpace space;
  for (const auto& [key, values] : grid) {
    TuneAxis axis{key, {}};
    for (const std::string& value : values) {
      CandidateOptions probe;  // the stored text, as a space file would give it
      ApplySetting(probe, key, value);
      axis.values.push_back(GetSetting(probe, key));
    }
    space.axes.push_back(std::move(axis));
  }
  return space;
}

}  // namespace

TuneSpace Table7Space() {
  return GridSpace({{"learner.discount", {"0.9", "0.99", "0.999"}},
                    {"learner.batch", {"32", "64", "128"}},
                    {"agent.learning_rate", {"1e-4", "3e-4", "1e-3"}},
                    {"agent.tau", {"0.005", "0.01", "0.05"}},
                    {"learner.reward_scale", {"0.1", "1", "5", "10"}}});
}

TuneSpace OnPolicyTable7Space() {
  // 16, 8 and 4 minibatches cut the default rollout of 4 x 128 rows into Table 7's batches of
  // 32, 64 and 128
  return GridSpace({{"learner.discount", {"0.9", "0.99", "0.999"}},
                    {"rollout.minibatches", {"16", "8", "4"}},
                    {"rollout.learning_rate", {"1e-4", "3e-4", "1e-3"}}});
}

TuneSpace DefaultTuneSpace(TrainerFamily family) {
  return family == TrainerFamily::kOnPolicy ? OnPolicyTable7Space() : Table7Space();
}

TuneSpace ParseTuneSpace(std::string_view toml_text, std::string_view source,
                         const CandidateOptions& base) {
  const toml::table root = ParseTomlOrFail(toml_text, source);
  TuneSpace space;
  bool has_grid = false;
  for (const auto& [key, node] : root) {
    const toml::table* table = node.as_table();
    if (key == "grid" && table) {
      has_grid = true;
      space.axes = ParseSettingAxes(source, "grid", *table, base);
    } else if (key == "halving" && table) {
      space.halving = ParseHalving(source, *table, base);
    } else {
      FailAtToml(source, key.source(), key.str(), "unknown section; expected [grid] or [halving]");
    }
  }
  if (!has_grid || space.axes.empty()) {
    FailAtToml(source, toml::source_region{}, "grid",
               "missing; expected a [grid] section with at least one setting");
  }
  return space;
}

TuneSpace LoadTuneSpace(const std::string& path, const CandidateOptions& base) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the search space: " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  return ParseTuneSpace(text.str(), path, base);
}

size_t CountConfigurations(const TuneSpace& space) {
  size_t count = 1;
  for (const TuneAxis& axis : space.axes) count *= axis.values.size();
  return space.axes.empty() ? 0 : count;
}

std::vector<Configuration> EnumerateConfigurations(const TuneSpace& space) {
  const size_t count = CountConfigurations(space);
  std::vector<Configuration> out;
  out.reserve(count);
  for (size_t index = 0; index < count; ++index) {
    Configuration configuration(space.axes.size());
    size_t rest = index;
    for (size_t a = space.axes.size(); a-- > 0;) {
      const TuneAxis& axis = space.axes[a];
      configuration[a] = {axis.key, axis.values[rest % axis.values.size()]};
      rest /= axis.values.size();
    }
    out.push_back(std::move(configuration));
  }
  return out;
}

nlohmann::json TuneSpaceToJson(const TuneSpace& space) {
  nlohmann::json axes = nlohmann::json::array();
  for (const TuneAxis& axis : space.axes)
    axes.push_back({{"key", axis.key}, {"values", axis.values}});
  nlohmann::json rungs = nlohmann::json::array();
  for (const TrialBudget& r : space.halving.rungs) {
    rungs.push_back({{"episodes", r.episodes}, {"seeds", r.seeds}});
  }
  return {{"axes", axes}, {"halving", {{"rungs", rungs}, {"keep", space.halving.keep}}}};
}

TuneSpace TuneSpaceFromJson(const nlohmann::json& json) {
  TuneSpace space;
  for (const nlohmann::json& axis : json.at("axes")) {
    space.axes.push_back(
        {axis.at("key").get<std::string>(), axis.at("values").get<std::vector<std::string>>()});
  }
  for (const nlohmann::json& rung : json.at("halving").at("rungs")) {
    space.halving.rungs.push_back({rung.at("episodes").get<int>(), rung.at("seeds").get<int>()});
  }
  space.halving.keep = json.at("halving").at("keep").get<double>();
  return space;
}

std::string ConfigurationText(const Configuration& configuration) {
  std::string out;
  for (const auto& [key, value] : configuration) {
    if (!out.empty()) out += " ";
    out += key + "=" + value;
  }
  return out;
}

}  // namespace metapg
