#include "metapg/config/experiment_config.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "metapg/config/config_fields.h"
#include "metapg/config/toml_location.h"
#include "metapg/core/error.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/graph/offered_inputs.h"
#include "metapg/graph/warm_start.h"
#include "metapg/rl/task_inputs.h"

namespace metapg {
namespace {

constexpr std::string_view kSections[] = {"experiment", "training", "workers", "genome"};

std::string_view NodeTypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

std::string Expected(FieldType type, const toml::node& node) {
  return "expected " + std::string(ExpectedText(type)) + ", got " + std::string(NodeTypeName(node));
}

// The node as a value of `type`; integers are accepted where a number is expected.
std::optional<FieldValue> ValueOf(const toml::node& node, FieldType type) {
  switch (type) {
    case FieldType::kInteger:
      if (const auto* i = node.as_integer()) return FieldValue(i->get());
      break;
    case FieldType::kFloat:
      if (const auto* f = node.as_floating_point()) return FieldValue(f->get());
      if (const auto* i = node.as_integer()) return FieldValue(static_cast<double>(i->get()));
      break;
    case FieldType::kBoolean:
      if (const auto* b = node.as_boolean()) return FieldValue(b->get());
      break;
    case FieldType::kString:
      if (const auto* s = node.as_string()) return FieldValue(s->get());
      break;
    case FieldType::kIntegerList:
      if (const auto* a = node.as_array()) {
        std::vector<int64_t> list;
        for (const toml::node& item : *a) {
          const auto* i = item.as_integer();
          if (i == nullptr) return std::nullopt;
          list.push_back(i->get());
        }
        return FieldValue(std::move(list));
      }
      break;
    case FieldType::kStringList:
      if (const auto* a = node.as_array()) {
        std::vector<std::string> list;
        for (const toml::node& item : *a) {
          const auto* text = item.as_string();
          if (text == nullptr) return std::nullopt;
          list.push_back(text->get());
        }
        return FieldValue(std::move(list));
      }
      break;
  }
  return std::nullopt;
}

// The text form ApplySetting takes ("64,64", "true", "0.0003").
std::string SettingText(const FieldValue& value) {
  struct Visitor {
    std::string operator()(int64_t x) const { return std::to_string(x); }
    std::string operator()(double x) const {
      char buf[64];
      auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), x);
      return std::string(buf, end);
    }
    std::string operator()(bool x) const { return x ? "true" : "false"; }
    std::string operator()(const std::string& x) const { return x; }
    std::string operator()(const std::vector<std::string>& x) const {
      std::string s;
      for (size_t i = 0; i < x.size(); ++i) s += (i > 0 ? "," : "") + x[i];
      return s;
    }
    std::string operator()(const std::vector<int64_t>& x) const {
      std::string s;
      for (size_t i = 0; i < x.size(); ++i) {
        if (i > 0) s += ',';
        s += std::to_string(x[i]);
      }
      return s;
    }
  };
  return std::visit(Visitor{}, value);
}

std::string KnownKeys(std::string_view section) {
  std::string known;
  for (const ConfigField& f : ConfigFields()) {
    if (f.section == section) known += (known.empty() ? "" : ", ") + std::string(f.key);
  }
  return known;
}

std::string KnownTrainingKeys() {
  std::string known;
  for (const SettingInfo& s : TrainingSettings()) {
    known += (known.empty() ? "" : ", ") + std::string(s.key);
  }
  return known;
}

const toml::table& SectionTable(std::string_view source, const toml::key& key,
                                const toml::node& node) {
  const toml::table* table = node.as_table();
  if (table == nullptr) {
    FailAtToml(source, key.source(), key.str(),
               "expected a section [" + std::string(key.str()) + "]");
  }
  return *table;
}

// Where each given key is, for the checks that span fields.
using Given = std::map<std::string, toml::source_region, std::less<>>;

void ParseFields(std::string_view source, std::string_view section, const toml::table& table,
                 ExperimentConfig& config, Given& given) {
  for (const auto& [key, node] : table) {
    const std::string full = std::string(section) + "." + std::string(key.str());
    const ConfigField* field = nullptr;
    for (const ConfigField& f : ConfigFields()) {
      if (f.section == section && f.key == key.str()) field = &f;
    }
    if (field == nullptr) {
      FailAtToml(source, key.source(), full,
                 "unknown key in [" + std::string(section) + "]; known: " + KnownKeys(section));
    }
    const std::optional<FieldValue> value = ValueOf(node, field->type);
    if (!value) FailAtToml(source, node.source(), full, Expected(field->type, node));
    if (const std::string problem = field->check(*value); !problem.empty()) {
      FailAtToml(source, node.source(), full, problem);
    }
    field->set(config, *value);
    given[full] = node.source();
  }
}

// [training] takes quoted dotted keys ("learner.batch" = 64) and nested tables
// ([training.learner] batch = 64) alike: both name the setting learner.batch.
void FlattenTraining(
    const toml::table& table, const std::string& prefix,
    std::vector<std::tuple<std::string, const toml::key*, const toml::node*>>& out) {
  for (const auto& [key, node] : table) {
    const std::string name = prefix + std::string(key.str());
    if (const toml::table* sub = node.as_table()) {
      FlattenTraining(*sub, name + ".", out);
    } else {
      out.emplace_back(name, &key, &node);
    }
  }
}

bool IsTrainingKey(std::string_view name) {
  for (const SettingInfo& s : TrainingSettings()) {
    if (s.key == name) return true;
  }
  return false;
}

void ParseTraining(std::string_view source, const toml::table& table, ExperimentConfig& config,
                   Given& given) {
  std::vector<std::tuple<std::string, const toml::key*, const toml::node*>> settings;
  FlattenTraining(table, "", settings);
  for (const auto& [name, key, node] : settings) {
    const std::string full = "training." + name;
    if (!IsTrainingKey(name)) {
      FailAtToml(source, key->source(), full,
                 "unknown key in [training]; known: " + KnownTrainingKeys());
    }
    const FieldType type = TrainingSettingType(name);
    const std::optional<FieldValue> value = ValueOf(*node, type);
    if (!value) FailAtToml(source, node->source(), full, Expected(type, *node));
    try {
      ApplySetting(config.training, name, SettingText(*value));
    } catch (const InputError& e) {
      // ApplySetting names the key itself; the location already does.
      std::string message = e.what();
      const std::string prefix = "setting '" + name + "': ";
      if (message.starts_with(prefix)) message.erase(0, prefix.size());
      FailAtToml(source, node->source(), full, message);
    }
    given[full] = node->source();
  }
}

const toml::source_region* GivenAt(const Given& given, std::string_view key) {
  const auto it = given.find(key);
  return it == given.end() ? nullptr : &it->second;
}

// Checks that span fields; the message points at the given key that takes part.
void CheckAcrossFields(std::string_view source, const ExperimentConfig& config,
                       const Given& given) {
  const int warm_size = WarmStart(config.evolution.warm_start, /*max_size=*/0).size();
  if (config.evolution.max_graph_size < warm_size) {
    const toml::source_region* at = GivenAt(given, "experiment.max_graph_size");
    if (at == nullptr) at = GivenAt(given, "experiment.warm_start");
    FailAtToml(source, at ? *at : toml::source_region{}, "experiment.max_graph_size",
               "expected at least " + std::to_string(warm_size) + ", the size of warm start '" +
                   config.evolution.warm_start + "', got " +
                   std::to_string(config.evolution.max_graph_size));
  }
  try {  // a warm start reading done_t on a task that never terminates
    CheckInputsOffered(WarmStart(config.evolution.warm_start, /*max_size=*/0),
                       TaskGraphInputs(config.env, config.training.train.trainer),
                       "warm start '" + config.evolution.warm_start + "'", config.env);
  } catch (const GraphError& e) {
    const toml::source_region* at = GivenAt(given, "experiment.warm_start");
    FailAtToml(source, at ? *at : toml::source_region{}, "experiment.warm_start", e.what());
  }
  std::string genome_key;
  if (const std::string problem = GenomeStartProblem(config.genome, config.training, &genome_key);
      !problem.empty()) {
    const toml::source_region* at = GivenAt(given, "genome");
    FailAtToml(source, at ? *at : toml::source_region{}, "genome." + genome_key, problem);
  }
  const std::set<uint64_t> train(config.training.seeds.begin(), config.training.seeds.end());
  for (uint64_t seed : config.evolution.validation_seeds) {
    if (train.count(seed) == 0) continue;
    std::string key = "experiment.validation_seeds";
    const toml::source_region* at = GivenAt(given, key);
    if (at == nullptr) {
      key = "training.seeds";
      at = GivenAt(given, key);
    }
    FailAtToml(
        source, at ? *at : toml::source_region{}, key,
        "validation seed " + std::to_string(seed) +
            " is also a training seed; S_valid must be disjoint from S_train (training.seeds = " +
            TrainingTomlLiteral("seeds", GetSetting(config.training, "seeds")) + ")");
  }
}

struct Entry {
  std::string name;     // "experiment.population", "training.learner.batch"
  std::string section;  // "experiment"
  std::string key;      // as written in the file: population, "learner.batch"
  std::string literal;  // 1000
  std::string_view description;
};

// Every field of a config, resolved, in file order.
std::vector<Entry> Entries(const ExperimentConfig& config) {
  std::vector<Entry> entries;
  for (std::string_view section : kSections) {
    if (section == "training") {
      for (const SettingInfo& s : TrainingSettings()) {
        const std::string key(s.key);
        entries.push_back({"training." + key, "training",
                           key.find('.') == std::string::npos ? key : "\"" + key + "\"",
                           TrainingTomlLiteral(key, GetSetting(config.training, key)),
                           s.description});
      }
      continue;
    }
    if (section == "genome") {
      if (!config.genome.enabled()) continue;  // no table: the config as before it existed
      entries.push_back({"genome.probability", "genome", "probability",
                         TomlLiteral(config.genome.probability), kGenomeProbabilityDescription});
      for (const SettingAxis& axis : config.genome.axes) {
        std::string literal = "[";
        for (const std::string& v : axis.values) {
          literal += (literal.size() > 1 ? ", " : "") + TrainingTomlLiteral(axis.key, v);
        }
        entries.push_back({"genome." + axis.key, "genome", "\"" + axis.key + "\"", literal + "]",
                           "the values this training setting may take"});
      }
      continue;
    }
    for (const ConfigField& f : ConfigFields()) {
      if (f.section != section) continue;
      entries.push_back({std::string(section) + "." + std::string(f.key), std::string(section),
                         std::string(f.key), TomlLiteral(f.get(config)), f.description});
    }
  }
  return entries;
}

}  // namespace

ExperimentConfig ParseExperimentConfig(std::string_view toml_text, std::string_view source) {
  const toml::table root = ParseTomlOrFail(toml_text, source);
  ExperimentConfig config;
  config.source = std::string(source);
  Given given;
  const toml::table* sections[std::size(kSections)] = {};
  for (const auto& [key, node] : root) {
    size_t i = 0;
    while (i < std::size(kSections) && kSections[i] != key.str()) ++i;
    if (i == std::size(kSections)) {
      FailAtToml(source, key.source(), key.str(),
                 node.is_table()
                     ? "unknown section; expected [experiment], [training], [workers] or "
                       "[genome]"
                     : "unknown key outside a section; expected [experiment], [training], "
                       "[workers] or [genome]");
    }
    sections[i] = &SectionTable(source, key, node);
  }
  if (sections[0]) ParseFields(source, "experiment", *sections[0], config, given);
  // env and preset are checked already; the training settings start from them.
  config.training = PresetOptions(config.preset, config.env);
  if (sections[1]) ParseTraining(source, *sections[1], config, given);
  if (sections[2]) ParseFields(source, "workers", *sections[2], config, given);
  if (sections[3]) {
    config.genome = ParseGenomeTable(source, *sections[3], config.training);
    given["genome"] = sections[3]->source();
  }
  // the warm start a config leaves out follows the task's actions and the trainer family
  // (SAC, discrete SAC, PPO or continuous PPO); "ppo" names continuous PPO on continuous actions
  const ActionSpace space = TaskGraphInputs(config.env).action_space;
  if (GivenAt(given, "experiment.warm_start") == nullptr) {
    config.evolution.warm_start = DefaultWarmStart(space, config.training.train.trainer);
  } else {
    config.evolution.warm_start = WarmStartForActions(config.evolution.warm_start, space);
  }
  CheckAcrossFields(source, config, given);
  return config;
}

ExperimentConfig WithTrainingOverrides(ExperimentConfig config,
                                       const std::vector<std::string>& sets) {
  if (sets.empty()) return config;
  ApplySettings(config.training, sets);
  for (const std::string& set : sets) config.source += " --set " + set;
  CheckAcrossFields(config.source, config, Given{});
  return config;
}

ExperimentConfig LoadExperimentConfig(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path + ": cannot read the experiment config: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseExperimentConfig(text.str(), path);
}

std::string ResolvedConfigToml(const ExperimentConfig& config) {
  std::string out =
      "# metapg experiment config, resolved from " + config.source +
      ": every field, the preset applied.\n"
      "# `metapg evolve` compares it with the stored one before resuming an experiment.\n";
  std::string section;
  for (const Entry& e : Entries(config)) {
    if (e.section != section) {
      section = e.section;
      out += "\n[" + section + "]\n";
    }
    out += "# " + std::string(e.description) + "\n" + e.key + " = " + e.literal + "\n";
  }
  return out;
}

std::string ConfigHash(const ExperimentConfig& config) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a
  for (const Entry& e : Entries(config)) {
    for (char c : e.name + "=" + e.literal + "\n") {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ull;
    }
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::string> ConfigDifferences(const ExperimentConfig& stored,
                                           const ExperimentConfig& given) {
  std::vector<Entry> a = Entries(stored);
  std::vector<Entry> b = Entries(given);
  // [genome] comes last and differs in its keys from config to config: compared by name
  const auto genome_part = [](std::vector<Entry>& entries) {
    const auto first = std::find_if(entries.begin(), entries.end(),
                                    [](const Entry& e) { return e.section == "genome"; });
    std::vector<Entry> genome(first, entries.end());
    entries.erase(first, entries.end());
    return genome;
  };
  const std::vector<Entry> genome_a = genome_part(a), genome_b = genome_part(b);
  std::vector<std::string> out;
  // an off-policy run never reads rollout.*: a change there (such as the continuous tasks'
  // on-policy defaults, new with issue 24) changes nothing it computes
  const bool off_policy = stored.training.train.trainer == TrainerFamily::kOffPolicy &&
                          given.training.train.trainer == TrainerFamily::kOffPolicy;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (off_policy && a[i].name.starts_with("training.rollout.")) continue;
    if (a[i].literal != b[i].literal) {
      out.push_back(a[i].name + ": " + a[i].literal + " -> " + b[i].literal);
    }
  }
  const auto find = [](const std::vector<Entry>& entries, const std::string& name) {
    return std::find_if(entries.begin(), entries.end(),
                        [&](const Entry& e) { return e.name == name; });
  };
  for (const Entry& e : genome_a) {
    const auto other = find(genome_b, e.name);
    const std::string now = other == genome_b.end() ? "(none)" : other->literal;
    if (now != e.literal) out.push_back(e.name + ": " + e.literal + " -> " + now);
  }
  for (const Entry& e : genome_b) {
    if (find(genome_a, e.name) == genome_a.end()) {
      out.push_back(e.name + ": (none) -> " + e.literal);
    }
  }
  return out;
}

}  // namespace metapg
