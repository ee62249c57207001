// The random-graph check (issue 12): 10,000 graphs made by the project's own mutation, from
// the SAC warm start and from random graphs, each through validation, the functional hash
// and one training update on tiny networks (half of them on a hostile batch of huge values).
// Nothing may crash or throw, and every non-finite case must be reported: as invalid by the hash,
// or as a diverged update. The counts are printed for the record.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/graph/graph.h"
#include "metapg/graph/op.h"
#include "metapg/graph/random_node.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/functional_hash.h"
#include "metapg/loss/noise_source.h"
#include "metapg/rl/learner.h"
#include "metapg/search/mutation.h"

namespace metapg {
namespace {

constexpr int kGraphs = 10'000;
constexpr int kObs = 3, kAction = 2, kBatch = 8;

// Ten inputs, up to `ops` random type-valid operation nodes, and each loss reading a random
// scalar node (a mean of a random tensor is added when none was drawn).
Graph RandomGraph(Rng& rng, int ops) {
  std::vector<Node> nodes;
  std::vector<ValueType> types;
  for (int i = 0; i < kNumInputs; ++i) {
    nodes.push_back({static_cast<Op>(i), {}});
    types.push_back(Info(static_cast<Op>(i)).input_type);
  }
  auto add = [&](const Node& node) {
    std::vector<ValueType> operands;
    for (int from : node.inputs) operands.push_back(types[from]);
    types.push_back(*CheckTypes(node.op, operands).type);
    nodes.push_back(node);
  };
  for (int i = 0; i < ops; ++i) {
    if (std::optional<Node> node = RandomOpNode(types, rng)) add(*node);
  }
  auto scalar_source = [&]() {
    std::vector<int> scalars;
    for (int i = kNumInputs; i < static_cast<int>(nodes.size()); ++i) {
      if (types[i].is_scalar()) scalars.push_back(i);
    }
    if (scalars.empty()) {
      RandomNodeOptions options;
      options.required_type = ValueType::Tensor(Shape::kScalar);
      std::optional<Node> node = RandomOpNode(types, rng, options);
      EXPECT_TRUE(node.has_value()) << "no scalar node can be drawn";
      add(*node);
      return static_cast<int>(nodes.size()) - 1;
    }
    return scalars[rng.UniformInt(scalars.size())];
  };
  const int policy_source = scalar_source();
  const int critic_source = scalar_source();
  nodes.push_back({Op::kPolicyLoss, {policy_source}});
  nodes.push_back({Op::kCriticLoss, {critic_source}});
  return Graph::FromNodes(std::move(nodes));
}

bool AllFinite(std::span<const float> values) {
  for (float v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

TEST(RandomGraphCheckTest, TenThousandGraphsValidateHashAndTrainOrReportWhyNot) {
  Rng rng(20261215);
  MutationOptions mutation;
  LearnerOptions learner_options;
  learner_options.batch = kBatch;
  learner_options.agent.hidden = {8, 8};
  std::vector<float> states(kBatch * kObs), actions(kBatch * kAction), rewards(kBatch),
      next_states(kBatch * kObs);

  int from_sac = 0, from_random = 0, invalid = 0, diverged = 0, trained = 0;
  std::map<std::string, int> reasons;  // invalid and diverged, by reason
  const Graph sac = WarmStart("sac");
  Graph parent = sac;
  for (int i = 0; i < kGraphs; ++i) {
    // a walk of mutations from SAC, restarted every few steps; every fourth walk starts from
    // a random graph instead
    if (i % 8 == 0) {
      parent = (i / 8) % 4 == 3 ? RandomGraph(rng, 10 + static_cast<int>(rng.UniformInt(40))) : sac;
    }
    const bool random_origin = (i / 8) % 4 == 3;
    Graph graph;
    try {
      Validate(parent);
      graph = Mutate(parent, rng, mutation).child;
      Validate(graph);  // Mutate promises a valid child
    } catch (const std::exception& e) {
      FAIL() << "graph " << i << ": " << e.what();
    }
    (random_origin ? from_random : from_sac) += 1;
    parent = graph;

    const FunctionalHash hash = ComputeFunctionalHash(graph);
    if (!hash.valid) {
      EXPECT_FALSE(hash.reason.empty()) << "graph " << i << " invalid without a reason";
      ++invalid;
      ++reasons["invalid: " + hash.reason.substr(0, hash.reason.find_first_of("0123456789("))];
      continue;
    }
    Rng init(DeriveSeed({20261215, static_cast<uint64_t>(i)}));
    Learner learner(graph, kObs, kAction, learner_options, init);
    // every other batch is hostile (huge states and rewards), so that updates blow up and
    // the divergence guards are exercised, not only the hash's
    const bool hostile = i % 2 == 1;
    const double scale = hostile ? 1e4 : 1.0, reward_scale = hostile ? 1e18 : 1.0;
    for (float& x : states) x = static_cast<float>(scale * init.Normal());
    for (float& x : next_states) x = static_cast<float>(scale * init.Normal());
    for (float& x : actions) x = static_cast<float>(init.Uniform(-1, 1));
    for (float& x : rewards) x = static_cast<float>(reward_scale * init.Normal());
    StreamNoise noise(init.NextU64());
    const UpdateResult update =
        learner.Update(states.data(), actions.data(), rewards.data(), next_states.data(), noise);
    bool finite = std::isfinite(update.policy_loss) && std::isfinite(update.critic_loss) &&
                  std::isfinite(update.policy_grad_norm) && std::isfinite(update.critic_grad_norm);
    for (Network n :
         {Network::kPolicy, Network::kQ1, Network::kQ2, Network::kQTarget1, Network::kQTarget2}) {
      finite = finite && AllFinite(learner.agent().parameters(n));
    }
    if (update.diverged) {
      EXPECT_FALSE(update.reason.empty()) << "graph " << i << " diverged without a reason";
      ++diverged;
      ++reasons["diverged: " + std::string(update.reason)];
    } else {
      EXPECT_TRUE(finite) << "graph " << i << ": a non-finite update was not reported";
      ++trained;
    }
  }
  std::printf(
      "random-graph check: %d graphs (%d from SAC, %d from random graphs): %d invalid, "
      "%d diverged on their first update, %d trained\n",
      kGraphs, from_sac, from_random, invalid, diverged, trained);
  for (const auto& [reason, count] : reasons) std::printf("  %5d %s\n", count, reason.c_str());
  EXPECT_EQ(invalid + diverged + trained, kGraphs);
  EXPECT_GT(trained, 0);
}

}  // namespace
}  // namespace metapg
