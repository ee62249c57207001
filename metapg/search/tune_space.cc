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

#include "metapg/config/toml_location.h"
#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"

namespace metapg {
namespace {

std::string Shortest(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, end);
}

// A grid value as the text ApplySetting reads: 64, 0.99, true, "f32", [64, 64] -> "64,64".
std::optional<std::string> ValueText(const toml::node& node) {
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) return Shortest(f->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* s = node.as_string()) return s->get();
  if (const auto* a = node.as_array()) {
    std::string out;
    for (const toml::node& item : *a) {
      const auto* i = item.as_integer();
      if (!i) return std::nullopt;
      if (!out.empty()) out += ",";
      out += std::to_string(i->get());
    }
    return out;
  }
  return std::nullopt;
}

bool KnownKey(std::string_view key) {
  for (const SettingInfo& s : TrainingSettings()) {
    if (s.key == key) return true;
  }
  return false;
}

std::string KnownKeys() {
  std::string out;
  for (const SettingInfo& s : TrainingSettings()) {
    if (s.key == "seeds" || s.key == "threads") continue;
    if (!out.empty()) out += ", ";
    out += s.key;
  }
  return out;
}

// Flattens [grid] written with quoted dotted keys, bare dotted keys or nested tables.
void CollectGrid(const toml::table& table, const std::string& prefix,
                 std::vector<std::tuple<std::string, const toml::key*, const toml::node*>>& out) {
  for (const auto& [key, node] : table) {
    const std::string full =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const toml::table* sub = node.as_table()) {
      CollectGrid(*sub, full, out);
    } else {
      out.emplace_back(full, &key, &node);
    }
  }
}

TuneAxis ParseAxis(std::string_view source, const std::string& key, const toml::key& key_node,
                   const toml::node& node, const CandidateOptions& base) {
  const std::string field = "grid." + key;
  if (!KnownKey(key) || key == "seeds" || key == "threads") {
    FailAtToml(source, key_node.source(), field,
               "not a training setting that can be tuned; known: " + KnownKeys());
  }
  const toml::array* values = node.as_array();
  if (!values || values->empty()) {
    FailAtToml(source, node.source(), field,
               "expected a non-empty array of values, e.g. [0.9, 0.99]");
  }
  TuneAxis axis{key, {}};
  std::set<std::string> seen;
  for (const toml::node& item : *values) {
    const std::optional<std::string> text = ValueText(item);
    if (!text)
      FailAtToml(source, item.source(), field, "expected a number, boolean or string value");
    CandidateOptions probe = base;
    try {
      ApplySetting(probe, key, *text);
    } catch (const InputError& e) {
      FailAtToml(source, item.source(), field, e.what());
    }
    std::string canonical = GetSetting(probe, key);
    if (!seen.insert(canonical).second) {
      FailAtToml(source, item.source(), field, "value " + *text + " is listed twice");
    }
    axis.values.push_back(std::move(canonical));
  }
  return axis;
}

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
      std::vector<std::tuple<std::string, const toml::key*, const toml::node*>> entries;
      CollectGrid(*table, "", entries);
      // toml++ keeps a table's keys sorted; the axes follow the file
      std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
        const toml::source_position pa = std::get<1>(a)->source().begin;
        const toml::source_position pb = std::get<1>(b)->source().begin;
        return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
      });
      for (const auto& [name, key_node, value] : entries) {
        space.axes.push_back(ParseAxis(source, name, *key_node, *value, base));
      }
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
