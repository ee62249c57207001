#include "metapg/config/genome_config.h"

#include <algorithm>

#include "metapg/config/toml_location.h"
#include "metapg/fitness/training_settings.h"

namespace metapg {

GenomeConfig ParseGenomeTable(std::string_view source, const toml::table& table,
                              const CandidateOptions& base) {
  GenomeConfig genome;
  if (const toml::node* p = table.get("probability")) {
    const std::optional<double> value = p->value<double>();
    if (!value || p->is_boolean() || !(*value >= 0.0 && *value <= 1.0)) {
      FailAtToml(source, p->source(), "genome.probability", "expected a probability in [0, 1]");
    }
    genome.probability = *value;
  }
  genome.axes = ParseSettingAxes(source, "genome", table, base, {"probability"});
  if (genome.axes.empty()) {
    FailAtToml(source, table.source(), "genome",
               "expected at least one training setting with its values, e.g. "
               "\"agent.learning_rate\" = [1e-4, 3e-4, 1e-3]");
  }
  if (std::none_of(genome.axes.begin(), genome.axes.end(),
                   [](const SettingAxis& a) { return a.values.size() >= 2; })) {
    FailAtToml(source, table.source(), "genome",
               "expected a setting with at least two values: with one each, a settings "
               "mutation has nothing to change");
  }
  return genome;
}

std::string GenomeStartProblem(const GenomeConfig& genome, const CandidateOptions& base,
                               std::string* key) {
  for (const SettingAxis& axis : genome.axes) {
    const std::string start = GetSetting(base, axis.key);
    if (std::find(axis.values.begin(), axis.values.end(), start) != axis.values.end()) continue;
    if (key) *key = axis.key;
    std::string listed;
    for (const std::string& v : axis.values) listed += (listed.empty() ? "" : ", ") + v;
    return "the [training] value " + start +
           ", where every individual starts, is not among the values (" + listed +
           "); list it or set [training] to one of them";
  }
  return "";
}

}  // namespace metapg
