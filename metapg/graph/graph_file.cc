#include "metapg/graph/graph_file.h"

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace metapg {

using nlohmann::json;

std::string GraphToJson(const Graph& graph) {
  // one node per line keeps files readable and diffs small.
  std::ostringstream out;
  out << "{\n  \"format\": \"" << kGraphFormatName << "\",\n  \"version\": " << kGraphFormatVersion
      << ",\n";
  // written only for discrete graphs, so continuous files stay as they always were
  if (graph.action_space() == ActionSpace::kDiscrete) out << "  \"action_space\": \"discrete\",\n";
  out << "  \"nodes\": [\n";
  for (int i = 0; i < graph.size(); ++i) {
    const Node& node = graph.node(i);
    json entry = {{"id", i}, {"op", std::string(Info(node.op).name)}};
    if (!node.inputs.empty()) entry["inputs"] = node.inputs;
    out << "    " << entry.dump() << (i + 1 < graph.size() ? ",\n" : "\n");
  }
  out << "  ]\n}\n";
  return out.str();
}

Graph GraphFromJson(std::string_view text, std::string_view source) {
  const std::string where(source);
  auto fail = [&](const std::string& message) -> GraphError {
    return GraphError(where + ": " + message);
  };
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // a parse error, or a number out of range
    throw fail(std::string("not valid JSON (") + e.what() + ")");
  }
  if (!doc.is_object()) throw fail("expected a JSON object at the top level");
  if (!doc.contains("format") || doc["format"] != kGraphFormatName) {
    throw fail("field 'format': expected \"" + std::string(kGraphFormatName) + "\"");
  }
  if (!doc.contains("version") || !doc["version"].is_number_integer()) {
    throw fail("field 'version': expected the integer " + std::to_string(kGraphFormatVersion));
  }
  if (doc["version"] != kGraphFormatVersion) {
    throw fail("field 'version': this metapg reads version " + std::to_string(kGraphFormatVersion) +
               ", the file has version " + doc["version"].dump());
  }
  ActionSpace space = ActionSpace::kContinuous;
  if (doc.contains("action_space")) {
    const json& value = doc["action_space"];
    if (value == "discrete") {
      space = ActionSpace::kDiscrete;
    } else if (value != "continuous") {
      throw fail("field 'action_space': expected \"continuous\" or \"discrete\", got " +
                 value.dump());
    }
  }
  if (!doc.contains("nodes") || !doc["nodes"].is_array()) {
    throw fail("field 'nodes': expected an array of nodes");
  }
  std::vector<Node> nodes;
  for (size_t i = 0; i < doc["nodes"].size(); ++i) {
    const json& entry = doc["nodes"][i];
    const std::string label = "node " + std::to_string(i);
    if (!entry.is_object()) throw fail(label + ": expected an object");
    if (!entry.contains("id") || !entry["id"].is_number_integer() || entry["id"] != i) {
      throw fail(label + ": field 'id' must be " + std::to_string(i) + " (its position)");
    }
    if (!entry.contains("op") || !entry["op"].is_string()) {
      throw fail(label + ": field 'op': expected an op name");
    }
    const std::string name = entry["op"];
    std::optional<Op> op = OpFromName(name);
    if (!op) throw fail(label + ": unknown op '" + name + "'");
    Node node{*op, {}};
    if (entry.contains("inputs")) {
      if (!entry["inputs"].is_array()) throw fail(label + ": field 'inputs': expected an array");
      for (const json& from : entry["inputs"]) {
        // an id past an int would wrap around to another node
        if (!from.is_number_integer() || from < 0 || from > std::numeric_limits<int>::max()) {
          throw fail(label + ": field 'inputs': expected node ids, got " + from.dump());
        }
        node.inputs.push_back(from.get<int>());
      }
    }
    for (const auto& [key, value] : entry.items()) {
      if (key != "id" && key != "op" && key != "inputs") {
        throw fail(label + ": unknown field '" + key + "'");
      }
    }
    nodes.push_back(std::move(node));
  }
  Graph graph = Graph::FromNodes(std::move(nodes), space);
  try {
    Validate(graph);
  } catch (const GraphError& e) {
    throw fail(e.what());
  }
  return graph;
}

Graph LoadGraphFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw GraphError(path + ": cannot open the graph file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return GraphFromJson(buffer.str(), path);
}

void SaveGraphFile(const Graph& graph, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write the graph file");
  out << GraphToJson(graph);
  if (!out) throw InputError(path + ": writing the graph file failed");
}

}  // namespace metapg
