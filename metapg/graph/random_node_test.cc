#include "metapg/graph/random_node.h"

#include <gtest/gtest.h>

#include <set>

#include "metapg/graph/warm_start.h"

namespace metapg {
namespace {

TEST(RandomNodeTest, EveryDrawIsTypeValidAndReadsEarlierNodes) {
  const Graph sac = SacGraph();
  std::vector<ValueType> types = Validate(sac);
  types.resize(sac.size() - kNumOutputs);
  Rng rng(1);
  std::set<Op> seen;
  for (int i = 0; i < 5000; ++i) {
    std::optional<Node> node = RandomOpNode(types, rng);
    ASSERT_TRUE(node.has_value());
    std::vector<ValueType> operand_types;
    for (int from : node->inputs) {
      ASSERT_GE(from, 0);
      ASSERT_LT(from, static_cast<int>(types.size()));
      operand_types.push_back(types[from]);
    }
    EXPECT_TRUE(CheckTypes(node->op, operand_types).type.has_value());
    seen.insert(node->op);
  }
  EXPECT_EQ(seen.size(), OperationOps().size()) << "every op can be generated";
}

TEST(RandomNodeTest, HonoursARequiredType) {
  std::vector<ValueType> types = Validate(SacGraph());
  types.resize(types.size() - kNumOutputs);
  Rng rng(2);
  RandomNodeOptions options;
  options.required_type = ValueType::Tensor(Shape::kScalar);
  for (int i = 0; i < 200; ++i) {
    std::optional<Node> node = RandomOpNode(types, rng, options);
    ASSERT_TRUE(node.has_value());
    std::vector<ValueType> operand_types;
    for (int from : node->inputs) operand_types.push_back(types[from]);
    EXPECT_EQ(CheckTypes(node->op, operand_types).type, options.required_type);
  }
}

TEST(RandomNodeTest, ReportsWhenNothingFits) {
  // over the networks alone no operation is possible.
  const std::vector<ValueType> types = {ValueType::CriticNetwork()};
  Rng rng(3);
  EXPECT_FALSE(
      RandomOpNode(types, rng, {.required_type = std::nullopt, .max_attempts = 50}).has_value());
}

}  // namespace
}  // namespace metapg
