#include "metapg/graph/graph_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    GraphFromJson(text, "g.json");
  } catch (const GraphError& e) {
    return e.what();
  }
  return "";
}

// The SAC file with one substring replaced.
std::string SacWith(const std::string& from, const std::string& to) {
  std::string text = GraphToJson(SacGraph());
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(GraphFileTest, RoundTripsThePaddedWarmStart) {
  const Graph graph = WarmStart("sac", 60, 5);
  EXPECT_EQ(GraphFromJson(GraphToJson(graph), "mem"), graph);
}

TEST(GraphFileTest, SavesAndLoadsFiles) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "metapg_graph_file_test.json").string();
  SaveGraphFile(SacGraph(), path);
  EXPECT_EQ(LoadGraphFile(path), SacGraph());
  std::remove(path.c_str());
  EXPECT_NE(std::string(ErrorOf("")).find("g.json: not valid JSON"), std::string::npos);
}

TEST(GraphFileTest, EveryMalformedFileGetsALineNamingTheProblem) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"{ nodes: [", "g.json: not valid JSON"},
      {"[]", "g.json: expected a JSON object"},
      {SacWith("\"metapg-graph\"", "\"other\""), "g.json: field 'format'"},
      {SacWith("\"version\": 1", "\"version\": 7"),
       "g.json: field 'version': this metapg reads version 1, the file has version 7"},
      {SacWith("\"version\": 1", "\"version\": \"1\""), "field 'version'"},
      {SacWith("\"nodes\"", "\"nodez\""), "field 'nodes'"},
      {SacWith("\"op\":\"sub\"", "\"op\":\"subtract\""), "node 16: unknown op 'subtract'"},
      {SacWith("{\"id\":16,\"inputs\":[12,15]", "{\"id\":16,\"inputs\":[12,15,3]"),
       "node 16 (sub): takes 2 operands, got 3"},
      {SacWith("{\"id\":12,\"inputs\":[10,11]", "{\"id\":12,\"inputs\":[10,20]"),
       "node 12 (log_prob): operand 1 refers to node 20, which is not an earlier node"},
      {SacWith("{\"id\":15,\"inputs\":[13,14]", "{\"id\":15,\"inputs\":[13,15]"),
       "node 15 (min): operand 1 refers to node 15"},
      {SacWith("{\"id\":13,\"inputs\":[1,5,11]", "{\"id\":13,\"inputs\":[1,5,6]"),
       "node 13 (q_value): operand 2 is [batch, state], expected [batch, action]"},
      {SacWith(",\n    {\"id\":36,\"inputs\":[34],\"op\":\"critic_loss\"}", ""),
       "the last two nodes must be the outputs"},
      {SacWith("{\"id\":14,", "{\"id\":41,"), "node 14: field 'id' must be 14"},
      {SacWith("{\"id\":14,", "{\"id\":14,\"colour\":1,"), "node 14: unknown field 'colour'"},
      {SacWith("{\"id\":14,\"inputs\":[2,5,11]", "{\"id\":14,\"inputs\":[2,5,\"x\"]"),
       "node 14: field 'inputs': expected node ids"},
      // a number too large for a double escaped as an internal error (found by
      // fuzz/graph_file_fuzzer); an id past an int wrapped around to node 11 (seen while
      // fixing that)
      {SacWith("{\"id\":14,\"inputs\":[2,5,11]", "{\"id\":14,\"inputs\":[2,5,4294967307]"),
       "node 14: field 'inputs': expected node ids, got 4294967307"},
      {SacWith("{\"id\":14,\"inputs\":[2,5,11]", "{\"id\":14,\"inputs\":[2,5,-1]"),
       "node 14: field 'inputs': expected node ids, got -1"},
      {SacWith("\"version\": 1", "\"version\": 266.6e86466"), "g.json: not valid JSON"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(c.text);
    EXPECT_NE(error.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "', got '" << error << "'";
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace metapg
