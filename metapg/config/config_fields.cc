#include "metapg/config/config_fields.h"

#include <charconv>
#include <climits>
#include <cmath>
#include <map>
#include <set>
#include <type_traits>

#include "metapg/config/experiment_config.h"
#include "metapg/core/error.h"
#include "metapg/env/registry.h"
#include "metapg/fitness/training_settings.h"
#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

using Check = std::function<std::string(const FieldValue&)>;

std::string Number(double x) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), x);  // shortest text that round-trips
  return std::string(buf, end);
}

// Integers >= min (and within int when the field is an int).
Check AtLeast(int64_t min, int64_t max = INT_MAX) {
  return [min, max](const FieldValue& v) -> std::string {
    const int64_t x = std::get<int64_t>(v);
    if (x < min)
      return "expected an integer >= " + std::to_string(min) + ", got " + std::to_string(x);
    if (x > max)
      return "expected an integer <= " + std::to_string(max) + ", got " + std::to_string(x);
    return "";
  };
}

Check InRange(double lo, double hi) {
  return [lo, hi](const FieldValue& v) -> std::string {
    const double x = std::get<double>(v);
    if (x >= lo && x <= hi) return "";
    return "expected a number in [" + Number(lo) + ", " + Number(hi) + "], got " + Number(x);
  };
}

Check Positive() {
  return [](const FieldValue& v) -> std::string {
    const double x = std::get<double>(v);
    if (x > 0 && std::isfinite(x)) return "";
    return "expected a finite number > 0, got " + Number(x);
  };
}

Check SeedList() {
  return [](const FieldValue& v) -> std::string {
    const auto& seeds = std::get<std::vector<int64_t>>(v);
    if (seeds.empty()) return "expected a non-empty array of seeds";
    std::set<int64_t> seen;
    for (int64_t s : seeds) {
      if (s < 0) return "expected seeds >= 0, got " + std::to_string(s);
      if (!seen.insert(s).second) return "seed " + std::to_string(s) + " is listed twice";
    }
    return "";
  };
}

// Names are checked by the module that owns them, so the known names live in one place.
Check Known(void (*probe)(const std::string&)) {
  return [probe](const FieldValue& v) -> std::string {
    try {
      probe(std::get<std::string>(v));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
}

// The fitness objectives NSGA-II maximizes: perf and gen, then optionally sample.
Check ObjectiveList() {
  return [](const FieldValue& v) -> std::string {
    const auto& list = std::get<std::vector<std::string>>(v);
    if (list == std::vector<std::string>{"perf", "gen"} ||
        list == std::vector<std::string>{"perf", "gen", "sample"}) {
      return "";
    }
    std::string got;
    for (const std::string& s : list) got += (got.empty() ? "" : ", ") + ("\"" + s + "\"");
    return "expected [\"perf\", \"gen\"] or [\"perf\", \"gen\", \"sample\"], got [" + got + "]";
  };
}

Check OneOf(std::vector<std::string> choices) {
  return [choices](const FieldValue& v) -> std::string {
    const std::string& s = std::get<std::string>(v);
    std::string list;
    for (const std::string& c : choices) {
      if (c == s) return "";
      list += (list.empty() ? "'" : " or '") + c + "'";
    }
    return "expected " + list + ", got '" + s + "'";
  };
}

template <typename T>
constexpr FieldType TypeOf() {
  if constexpr (std::is_same_v<T, std::string>) return FieldType::kString;
  if constexpr (std::is_same_v<T, std::vector<std::string>>) return FieldType::kStringList;
  if constexpr (std::is_same_v<T, bool>) return FieldType::kBoolean;
  if constexpr (std::is_floating_point_v<T>) return FieldType::kFloat;
  if constexpr (std::is_integral_v<T>) return FieldType::kInteger;
  return FieldType::kIntegerList;
}

template <typename T>
FieldValue ToValue(const T& x) {
  if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, bool> ||
                std::is_same_v<T, std::vector<std::string>>) {
    return x;
  }
  if constexpr (std::is_floating_point_v<T>) return static_cast<double>(x);
  if constexpr (std::is_integral_v<T>) return static_cast<int64_t>(x);
  if constexpr (std::is_same_v<T, std::vector<uint64_t>>) {
    return std::vector<int64_t>(x.begin(), x.end());
  }
}

template <typename T>
void FromValue(const FieldValue& v, T& x) {
  if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, bool> ||
                std::is_same_v<T, std::vector<std::string>>) {
    x = std::get<T>(v);
  }
  if constexpr (std::is_floating_point_v<T>) x = static_cast<T>(std::get<double>(v));
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    x = static_cast<T>(std::get<int64_t>(v));
  }
  if constexpr (std::is_same_v<T, std::vector<uint64_t>>) {
    const auto& list = std::get<std::vector<int64_t>>(v);
    x.assign(list.begin(), list.end());
  }
}

// `access` returns a reference to the field inside a config.
template <typename Access>
ConfigField Field(std::string_view section, std::string_view key, std::string_view description,
                  Access access, Check check) {
  using T = std::remove_cvref_t<decltype(access(std::declval<ExperimentConfig&>()))>;
  ConfigField f{section, key, TypeOf<T>(), description, nullptr, nullptr, std::move(check)};
  // reading goes through the same accessor; it does not write.
  f.get = [access](const ExperimentConfig& c) {
    return ToValue(access(const_cast<ExperimentConfig&>(c)));
  };
  f.set = [access](ExperimentConfig& c, const FieldValue& v) { FromValue(v, access(c)); };
  return f;
}

#define METAPG_FIELD(member) \
  [](ExperimentConfig & c) -> auto& { return c.member; }

std::vector<ConfigField> BuildFields() {
  constexpr std::string_view kExp = "experiment";
  constexpr std::string_view kWork = "workers";
  return {
      Field(kExp, "env", "environment (pendulum, cartpole_swingup, walker_walk, ...)",
            METAPG_FIELD(env), Known([](const std::string& s) { FindEnv(s); })),
      Field(kExp, "preset", "base of [training]: \"paper\" (Tables 2-3) or \"quick\" (a laptop)",
            METAPG_FIELD(preset),
            Known([](const std::string& s) { PresetOptions(s, "pendulum"); })),
      Field(kExp, "seed", "experiment seed: every random stream derives from it",
            METAPG_FIELD(evolution.seed), AtLeast(0, INT64_MAX)),
      Field(kExp, "population", "P_max, the population kept by NSGA-II (paper §4.1: 1000)",
            METAPG_FIELD(evolution.population), AtLeast(2)),
      Field(kExp, "offspring", "|Q_t|, children per generation (FACTS §7.10: 1000)",
            METAPG_FIELD(evolution.offspring), AtLeast(1)),
      Field(kExp, "generations", "G, generations after the initial one (not stated in the paper)",
            METAPG_FIELD(evolution.generations), AtLeast(0)),
      Field(kExp, "max_graph_size", "nodes per graph; the warm start is padded to it (App. E: 60)",
            METAPG_FIELD(evolution.max_graph_size), AtLeast(1)),
      Field(kExp, "warm_start",
            "graph of the initial population (\"sac\"; \"sac_done\" on a task that can "
            "terminate; \"sac_discrete\" (the default there), \"dqn\", \"dqn_clipped\" or "
            "\"dqn_reg\" on a discrete one)",
            METAPG_FIELD(evolution.warm_start),
            Known([](const std::string& s) { WarmStart(s, /*max_size=*/0); })),
      Field(kExp, "node_mutation_probability",
            "chance that a mutation replaces nodes rather than one edge (App. E: 0.5)",
            METAPG_FIELD(evolution.node_mutation_probability), InRange(0, 1)),
      Field(kExp, "repeats", "independent repeats of the search, fronts merged (paper: 10)",
            METAPG_FIELD(evolution.repeats), AtLeast(1)),
      Field(kExp, "validation_seeds", "S_valid, disjoint from the training seeds (1000..1009)",
            METAPG_FIELD(evolution.validation_seeds), SeedList()),
      Field(kExp, "validate",
            "what meta-validation re-evaluates: \"final\" population or \"all\" distinct graphs",
            METAPG_FIELD(evolution.validate), OneOf({"final", "all"})),
      Field(kExp, "objectives",
            "fitness objectives NSGA-II maximizes: [\"perf\", \"gen\"] (the paper's) or "
            "[\"perf\", \"gen\", \"sample\"] (f_sample: the area under the training return curve)",
            METAPG_FIELD(evolution.objectives), ObjectiveList()),
      Field(kWork, "count", "worker processes; 0 is one per core", METAPG_FIELD(workers.count),
            AtLeast(0)),
      Field(kWork, "evaluation_timeout_seconds", "a candidate running longer fails its attempt",
            METAPG_FIELD(workers.evaluation_timeout_seconds), Positive()),
      Field(kWork, "memory_limit_mb",
            "resident memory (MB) per seed a worker trains at once: a job on N threads "
            "may use N times it; 0 is none",
            METAPG_FIELD(workers.memory_limit_mb), AtLeast(0)),
      Field(kWork, "max_attempts", "tries of a job before it is recorded as failed (worst fitness)",
            METAPG_FIELD(workers.max_attempts), AtLeast(1)),
      Field(kWork, "lease_seconds", "a job whose worker stops renewing for this long is retried",
            METAPG_FIELD(workers.lease_seconds), Positive()),
  };
}

#undef METAPG_FIELD

bool Accepts(std::string_view key, std::string_view text) {
  CandidateOptions probe;
  try {
    ApplySetting(probe, key, text);
  } catch (const InputError&) {
    return false;
  }
  return true;
}

std::map<std::string, FieldType, std::less<>> ProbeTrainingTypes() {
  std::map<std::string, FieldType, std::less<>> types;
  for (const SettingInfo& s : TrainingSettings()) {
    FieldType t = FieldType::kInteger;
    if (Accepts(s.key, "true")) {
      t = FieldType::kBoolean;
    } else if (Accepts(s.key, "1,2")) {
      t = FieldType::kIntegerList;
    } else if (Accepts(s.key, "0.5")) {
      t = FieldType::kFloat;
    } else if (!Accepts(s.key, "1")) {
      t = FieldType::kString;  // takes none of the typed forms: a name, like "bf16"
    }
    types.emplace(std::string(s.key), t);
  }
  return types;
}

std::string EscapeCell(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string_view ExpectedText(FieldType type) {
  switch (type) {
    case FieldType::kInteger:
      return "an integer";
    case FieldType::kFloat:
      return "a number";
    case FieldType::kBoolean:
      return "true or false";
    case FieldType::kString:
      return "a string";
    case FieldType::kIntegerList:
      return "an array of integers";
    case FieldType::kStringList:
      return "an array of strings";
  }
  return "";
}

std::string_view TypeName(FieldType type) {
  switch (type) {
    case FieldType::kInteger:
      return "integer";
    case FieldType::kFloat:
      return "float";
    case FieldType::kBoolean:
      return "boolean";
    case FieldType::kString:
      return "string";
    case FieldType::kIntegerList:
      return "integer array";
    case FieldType::kStringList:
      return "string array";
  }
  return "";
}

const std::vector<ConfigField>& ConfigFields() {
  static const std::vector<ConfigField> fields = BuildFields();
  return fields;
}

FieldType TrainingSettingType(std::string_view key) {
  static const auto types = ProbeTrainingTypes();
  const auto it = types.find(key);
  if (it == types.end()) throw InternalError("unknown training setting '" + std::string(key) + "'");
  return it->second;
}

std::string TomlLiteral(const FieldValue& value) {
  struct Visitor {
    std::string operator()(int64_t x) const { return std::to_string(x); }
    std::string operator()(double x) const {
      std::string s = Number(x);
      // toml reads "3600" as an integer; keep floats floats.
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
      return s;
    }
    std::string operator()(bool x) const { return x ? "true" : "false"; }
    std::string operator()(const std::vector<std::string>& x) const {
      std::string out = "[";
      for (size_t i = 0; i < x.size(); ++i) out += (i > 0 ? ", " : "") + (*this)(x[i]);
      return out + "]";
    }
    std::string operator()(const std::string& x) const {
      std::string out = "\"";
      for (unsigned char c : x) {
        if (c == '"' || c == '\\') {
          out += '\\';
          out += static_cast<char>(c);
        } else if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
      }
      return out + "\"";
    }
    std::string operator()(const std::vector<int64_t>& x) const {
      std::string out = "[";
      for (size_t i = 0; i < x.size(); ++i) {
        if (i > 0) out += ", ";
        out += std::to_string(x[i]);
      }
      return out + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

std::string TrainingTomlLiteral(std::string_view key, const std::string& text) {
  switch (TrainingSettingType(key)) {
    case FieldType::kFloat:
      if (text.find_first_of(".eEn") == std::string::npos) return text + ".0";
      return text;
    case FieldType::kIntegerList: {
      std::string out = "[";
      for (char c : text) out += c == ',' ? std::string(", ") : std::string(1, c);
      return out + "]";
    }
    case FieldType::kString:
      return "\"" + text + "\"";  // the names these keys take need no escaping
    default:
      return text;  // integers and booleans are written as toml writes them
  }
}

std::string ConfigFieldsMarkdown() {
  const ExperimentConfig defaults;
  std::string out;
  for (std::string_view section : {"experiment", "workers"}) {
    out += "### [" + std::string(section) + "]\n\n";
    out += "| key | type | default | description |\n|---|---|---|---|\n";
    for (const ConfigField& f : ConfigFields()) {
      if (f.section != section) continue;
      out += "| `" + std::string(f.key) + "` | " + std::string(TypeName(f.type)) + " | `" +
             TomlLiteral(f.get(defaults)) + "` | " + EscapeCell(f.description) + " |\n";
    }
    out += "\n";
  }
  const CandidateOptions paper = PresetOptions("paper", "pendulum");
  const CandidateOptions quick = PresetOptions("quick", "pendulum");
  out += "### [training]\n\n";
  out += "| key | type | `paper` (pendulum) | `quick` (pendulum) | description |\n";
  out += "|---|---|---|---|---|\n";
  for (const SettingInfo& s : TrainingSettings()) {
    out += "| `" + std::string(s.key) + "` | " + std::string(TypeName(TrainingSettingType(s.key))) +
           " | `" + TrainingTomlLiteral(s.key, GetSetting(paper, s.key)) + "` | `" +
           TrainingTomlLiteral(s.key, GetSetting(quick, s.key)) + "` | " +
           EscapeCell(s.description) + " |\n";
  }
  return out;
}

}  // namespace metapg
