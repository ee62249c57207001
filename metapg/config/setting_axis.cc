#include "metapg/config/setting_axis.h"

#include <algorithm>
#include <charconv>
#include <optional>
#include <set>
#include <tuple>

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

// A value as the text ApplySetting reads: 64, 0.99, true, "f32", [64, 64] -> "64,64".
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

bool Settable(std::string_view key) {
  if (key == "seeds" || key == "threads") return false;
  for (const SettingInfo& s : TrainingSettings()) {
    if (s.key == key) return true;
  }
  return false;
}

std::string KnownKeys() {
  std::string out;
  for (const SettingInfo& s : TrainingSettings()) {
    if (!Settable(s.key)) continue;
    if (!out.empty()) out += ", ";
    out += s.key;
  }
  return out;
}

using Entry = std::tuple<std::string, const toml::key*, const toml::node*>;

void Collect(const toml::table& table, const std::string& prefix, std::vector<Entry>& out) {
  for (const auto& [key, node] : table) {
    const std::string full =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const toml::table* sub = node.as_table()) {
      Collect(*sub, full, out);
    } else {
      out.emplace_back(full, &key, &node);
    }
  }
}

SettingAxis ParseAxis(std::string_view source, std::string_view section, const std::string& key,
                      const toml::key& key_node, const toml::node& node,
                      const CandidateOptions& base) {
  const std::string field = std::string(section) + "." + key;
  if (!Settable(key)) {
    FailAtToml(source, key_node.source(), field,
               "not a training setting that can be tuned; known: " + KnownKeys());
  }
  const toml::array* values = node.as_array();
  if (!values || values->empty()) {
    FailAtToml(source, node.source(), field,
               "expected a non-empty array of values, e.g. [0.9, 0.99]");
  }
  SettingAxis axis{key, {}};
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

}  // namespace

std::vector<SettingAxis> ParseSettingAxes(std::string_view source, std::string_view section,
                                          const toml::table& table, const CandidateOptions& base,
                                          const std::vector<std::string_view>& skip) {
  std::vector<Entry> entries;
  for (const auto& [key, node] : table) {
    if (std::find(skip.begin(), skip.end(), key.str()) != skip.end()) continue;
    if (const toml::table* sub = node.as_table()) {
      Collect(*sub, std::string(key.str()), entries);
    } else {
      entries.emplace_back(std::string(key.str()), &key, &node);
    }
  }
  // toml++ keeps a table's keys sorted; the axes follow the file
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    const toml::source_position pa = std::get<1>(a)->source().begin;
    const toml::source_position pb = std::get<1>(b)->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  std::vector<SettingAxis> axes;
  for (const auto& [name, key_node, value] : entries) {
    axes.push_back(ParseAxis(source, section, name, *key_node, *value, base));
  }
  return axes;
}

}  // namespace metapg
