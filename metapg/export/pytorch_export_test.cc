// The exported PyTorch code computes what the interpreter computes: for SAC, the quick
// preset's Pareto front and the next graphs of its run (testdata/), a graph where
// stop-gradients and ties matter, and graphs made by the mutation code, and for discrete
// actions the four discrete warm starts, a graph by hand and mutated ones, the test writes a
// fixture from C++ (tiny networks' weights, a batch, the noise of every sample, the exported
// modules), runs them under Debian's python3-torch (pytorch_export_check.py), and compares
// both losses and every parameter gradient with the interpreter's, and the routing: what
// loss_pi.backward() and loss_q.backward() may train.

#include "metapg/export/pytorch_export.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "metapg/core/rng.h"
#include "metapg/graph/canonical.h"
#include "metapg/graph/graph_file.h"
#include "metapg/graph/graph_inputs.h"
#include "metapg/graph/warm_start.h"
#include "metapg/loss/loss_program.h"
#include "metapg/nn/network_shapes.h"
#include "metapg/search/mutation.h"

namespace metapg {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Tiny networks and batch (the test is about the ops, not the sizes).
constexpr int kBatch = 6, kObs = 3, kAction = 2;
constexpr int kNumActions = 3;  // discrete: every action is taken in the batch
const std::vector<int> kHidden = {8};
constexpr float kDiscount = 0.99f;

// Tolerance, relative to the largest magnitude of the quantity compared (at least 1): both
// sides compute in float32 with different association (LibTorch's blocked matrix products
// and reductions, our double accumulators rounded once), so they differ by a few float32
// roundings (6e-8 each) per op on the path, amplified by the graph's own conditioning (a
// graph chains up to ~50 ops; products, exponentials and divisions amplify an input's
// rounding). Measured worst over these graphs: 4.2e-6. 1e-4 leaves room for another BLAS and
// torch version, and stays far below any error of form: a wrong op, a missing stop-gradient
// or a mis-routed gradient changes results at order 1 (removing the detach, the tie rule or
// log_prob's tails each fails this test).
constexpr double kTolerance = 1e-4;

struct Case {
  std::string name;
  Graph graph;
};

// What the interpreter computed on one case, and the inputs it computed it from.
struct Computed {
  json fixture;
  LossValues losses;
  std::vector<float> grad_policy, grad_q1, grad_q2;
  bool finite = true;
  bool trains_both = false;  // each loss reaches the parameters it trains
};

std::vector<float> Draw(size_t n, Rng& rng, double low, double high) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.Uniform(low, high));
  return v;
}

bool AllFinite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

Computed RunInterpreter(const Case& c, uint64_t seed) {
  const ActionSpace space = c.graph.action_space();
  const bool discrete = space == ActionSpace::kDiscrete;
  const int action = discrete ? kNumActions : kAction;  // action dims, or the number of actions
  const Mlp policy(PolicyShape(space, kObs, action, kHidden));
  const Mlp critic(CriticShape(space, kObs, action, kHidden));
  Rng rng(seed);
  // weights and biases all drawn (metapg's initializer zeroes biases; the test wants them).
  const std::vector<float> p = Draw(policy.parameter_count(), rng, -0.7, 0.7);
  const std::vector<float> q1 = Draw(critic.parameter_count(), rng, -0.7, 0.7);
  const std::vector<float> q2 = Draw(critic.parameter_count(), rng, -0.7, 0.7);
  const std::vector<float> t1 = Draw(critic.parameter_count(), rng, -0.7, 0.7);
  const std::vector<float> t2 = Draw(critic.parameter_count(), rng, -0.7, 0.7);
  const std::vector<float> s = Draw(kBatch * kObs, rng, -2, 2);
  const std::vector<float> s1 = Draw(kBatch * kObs, rng, -2, 2);
  std::vector<float> a;
  if (discrete) {  // indices; rows 0-2 take each action, the others are drawn
    for (int i = 0; i < kBatch; ++i) {
      a.push_back(static_cast<float>(i < kNumActions ? i : rng.UniformInt(kNumActions)));
    }
  } else {
    a = Draw(kBatch * kAction, rng, -1, 1);
    // actions in both clipped tails of log_prob, and on the clip itself
    a[0] = 1.0f;
    a[3] = -0.9995f;
    a[5] = 0.999f;
  }
  const std::vector<float> r = Draw(kBatch, rng, 0, 5);
  // drawn last, so the other inputs are what they were before dones existed
  std::vector<float> d(kBatch);
  for (float& x : d) x = rng.Uniform() < 0.5 ? 1.0f : 0.0f;
  d[0] = 1.0f;
  d[1] = 0.0f;

  Computed out;
  LossProgram program(c.graph, policy, critic, {kBatch, kObs, action});
  out.grad_policy.resize(p.size());
  out.grad_q1.resize(q1.size());
  out.grad_q2.resize(q2.size());
  StreamNoise noise(seed);
  out.losses = program.Run({s.data(), s1.data(), a.data(), r.data(), kDiscount, d.data()},
                           {p.data(), q1.data(), q2.data(), t1.data(), t2.data()}, noise,
                           {out.grad_policy.data(), out.grad_q1.data(), out.grad_q2.data()});
  out.trains_both = program.policy_loss_reaches_policy() && program.critic_loss_reaches_critics();
  out.finite = std::isfinite(out.losses.policy_loss) && std::isfinite(out.losses.critic_loss) &&
               AllFinite(out.grad_policy) && AllFinite(out.grad_q1) && AllFinite(out.grad_q2);

  // the ε each sample drew, in canonical node order (the order the export numbers them).
  json noises = json::array();
  const Graph& g = program.graph();
  for (int i = 0; i < g.size(); ++i) {
    if (g.node(i).op != Op::kSample) continue;
    const Matrix& e = program.value(i).noise;
    noises.push_back(std::vector<float>(e.data(), e.data() + e.size()));
  }
  out.fixture = {{"name", c.name},    {"module", c.name + ".py"},
                 {"obs", kObs},       {"action", action},
                 {"batch", kBatch},   {"hidden", kHidden},
                 {"policy", p},       {"q1", q1},
                 {"q2", q2},          {"q1_target", t1},
                 {"q2_target", t2},   {"states", s},
                 {"next_states", s1}, {"actions", a},
                 {"rewards", r},      {"gamma", kDiscount},
                 {"noise", noises}};
  out.fixture["discrete"] = discrete;
  // only a module that reads done_t takes the batch's dones
  if (program.reads_done()) out.fixture["dones"] = d;
  return out;
}

// The ops of the code an export holds: those of the canonical (live) graph.
std::set<Op> LiveOps(const Graph& graph) {
  const Graph canonical = Canonicalize(graph);
  std::set<Op> ops;
  for (const Node& node : canonical.nodes()) ops.insert(node.op);
  return ops;
}

// Graphs from the mutation code: random walks from the warm start `start` with a fixed seed
// (restarted every kWalkLength mutations, so they stay near graphs that train), keeping each
// graph whose live ops add to what the cases so far exercise, where both losses reach the
// parameters they train (so gradients flow through the new ops), and whose interpreter
// results are finite (a non-finite loss is a divergence, scored as such; nothing to
// compare). Stops once `covered` holds every op of `wanted`.
constexpr int kWalkLength = 40;
std::vector<Case> MutatedCases(std::string_view start, const std::set<Op>& wanted,
                               std::set<Op>& covered, int max_cases) {
  std::vector<Case> cases;
  Rng rng(20261215);
  const Graph warm_start = WarmStart(start, kDefaultMaxGraphSize, 7);
  const std::string prefix = start == "sac" ? "mutated_" : "mutated_" + std::string(start) + "_";
  MutationOptions options;
  options.inputs = warm_start.inputs();  // the paper's ten for sac; with done_t if it reads it
  Graph graph = warm_start;
  for (int step = 0; step < 20000 && static_cast<int>(cases.size()) < max_cases; ++step) {
    graph = Mutate(step % kWalkLength == 0 ? warm_start : graph, rng, options).child;
    const std::set<Op> ops = LiveOps(graph);
    if (std::includes(covered.begin(), covered.end(), ops.begin(), ops.end())) continue;
    Case c{prefix + std::to_string(step), graph};
    const Computed computed = RunInterpreter(c, step);
    if (!computed.finite || !computed.trains_both) continue;
    covered.insert(ops.begin(), ops.end());
    cases.push_back(std::move(c));
    if (std::includes(covered.begin(), covered.end(), wanted.begin(), wanted.end())) break;
  }
  return cases;
}

constexpr int In(Op input) { return static_cast<int>(input); }

// Where a stop-gradient changes a gradient (in SAC it does not: the target it guards reads
// only networks the critic pass does not train), where a tie splits one, and log_prob's
// clipped tails (the batch's actions reach them; SAC's own samples do not):
//   L_π = E[sg(log π(ã|s)) · (log π(ã|s) − Q1(s, ã))] + E[max(sg(Q2(s, ã)), Q2(s, ã))]
//         + E[log π(a|s)]
//   L_Q = E[(sg(Q1(s, a)) − Q2(s, a))²] + E[min(sg(Q1(s, a)), Q1(s, a))]
Case StopGradientAndTieCase() {
  Graph g = Graph::WithInputs();
  const int dist = g.Add(Op::kActionDist, {In(Op::kPolicy), In(Op::kState)});
  const int sample = g.Add(Op::kSample, {dist});
  const int log_pi = g.Add(Op::kLogProb, {dist, sample});
  const int q1_pi = g.Add(Op::kQValue, {In(Op::kQ1), In(Op::kState), sample});
  const int weighted =
      g.Add(Op::kMul2, {g.Add(Op::kStopGradient, {log_pi}), g.Add(Op::kSub, {log_pi, q1_pi})});
  const int q2_pi = g.Add(Op::kQValue, {In(Op::kQ2), In(Op::kState), sample});
  const int tie_pi = g.Add(Op::kMax2, {g.Add(Op::kStopGradient, {q2_pi}), q2_pi});
  // the batch's actions sit in both clipped tails of log_prob (RunInterpreter)
  const int log_pi_taken = g.Add(Op::kLogProb, {dist, In(Op::kAction)});
  const int policy_loss =
      g.Add(Op::kAdd3, {g.Add(Op::kMeanAll, {weighted}), g.Add(Op::kMeanAll, {tie_pi}),
                        g.Add(Op::kMeanAll, {log_pi_taken})});
  const int q1 = g.Add(Op::kQValue, {In(Op::kQ1), In(Op::kState), In(Op::kAction)});
  const int q2 = g.Add(Op::kQValue, {In(Op::kQ2), In(Op::kState), In(Op::kAction)});
  const int sg_q1 = g.Add(Op::kStopGradient, {q1});
  const int fit = g.Add(Op::kMeanAll, {g.Add(Op::kSquaredDiff, {sg_q1, q2})});
  const int tie_q = g.Add(Op::kMeanAll, {g.Add(Op::kMin2, {sg_q1, q1})});
  g.AddOutputs(policy_loss, g.Add(Op::kAdd2, {fit, tie_q}));
  return {"stop_gradients_and_ties", g};
}

// The quick preset's front and the next meta-validated graphs of its run (testdata/README.md).
std::vector<Case> EvolvedCases() {
  std::vector<Case> cases;
  for (const auto& entry : fs::directory_iterator(METAPG_EXPORT_TESTDATA)) {
    if (entry.path().extension() != ".json") continue;
    cases.push_back({entry.path().stem().string(), LoadGraphFile(entry.path())});
  }
  std::sort(cases.begin(), cases.end(),
            [](const Case& a, const Case& b) { return a.name < b.name; });
  return cases;
}

// Every op a graph for `space` can hold: the inputs of a task that terminates, the
// operations mutation draws for the space, and the outputs.
std::set<Op> SpaceOps(ActionSpace space) {
  std::set<Op> ops;
  for (Op op : InputOps({.done = true, .action_space = space})) ops.insert(op);
  for (Op op : OperationOps(space)) ops.insert(op);
  ops.insert(Op::kPolicyLoss);
  ops.insert(Op::kCriticLoss);
  return ops;
}

// The largest difference seen over every compared quantity (printed, for the record).
double worst_seen = 0.0;

double WorstRelative(const std::vector<float>& ours, const json& theirs) {
  double scale = 1.0, worst = 0.0;
  for (float v : ours) scale = std::max(scale, std::abs(static_cast<double>(v)));
  for (size_t i = 0; i < ours.size(); ++i) {
    worst = std::max(worst, std::abs(ours[i] - theirs[i].get<double>()) / scale);
  }
  worst_seen = std::max(worst_seen, worst);
  return worst;
}

// A gradient PyTorch reports for a network: absent (null) or all zeros.
bool IsZero(const json& grad) {
  if (grad.is_null()) return true;
  return std::all_of(grad.begin(), grad.end(), [](const json& x) { return x.get<double>() == 0; });
}

void ExpectGradient(const std::vector<float>& ours, const json& theirs, const std::string& what) {
  if (theirs.is_null()) {  // no path to these parameters in PyTorch: ours must be zero too
    EXPECT_TRUE(std::all_of(ours.begin(), ours.end(), [](float x) { return x == 0.0f; }))
        << what << ": PyTorch computed none, the interpreter a non-zero one";
    return;
  }
  ASSERT_EQ(theirs.size(), ours.size()) << what;
  EXPECT_LE(WorstRelative(ours, theirs), kTolerance) << what;
}

// Exports every case, runs the modules under python3-torch on the interpreter's fixture and
// compares both losses, every parameter gradient and the routing. `what` names the cases in
// the printed summary.
void ExpectPytorchMatchesTheInterpreter(const std::vector<Case>& cases, const std::string& what) {
  // one directory per process (worktrees may run this test at once); kept if a check fails
  const fs::path dir =
      fs::temp_directory_path() / ("metapg_pytorch_export_test." + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::map<std::string, Computed> computed;
  json manifest = {{"cases", json::array()}};
  for (size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    Computed result = RunInterpreter(c, 1000 + k);
    ASSERT_TRUE(result.finite) << c.name << ": the interpreter's results are not finite";
    std::ofstream(dir / (c.name + ".py")) << ExportPytorch(c.graph, {.source = c.name});
    manifest["cases"].push_back(result.fixture);
    computed.emplace(c.name, std::move(result));
  }
  std::ofstream(dir / "manifest.json") << manifest.dump();

  const std::string command =
      std::string(METAPG_PYTHON3) + " " + METAPG_EXPORT_CHECK_SCRIPT + " " + dir.string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << "the exported code failed to run: " << command;
  std::ifstream results_file(dir / "results.json");
  ASSERT_TRUE(results_file) << "no results.json";
  const json results = json::parse(results_file)["results"];

  worst_seen = 0.0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Computed& ours = computed.at(c.name);
    const json& theirs = results.at(c.name);
    const double pi = theirs["loss_pi"].get<double>(), q = theirs["loss_q"].get<double>();
    worst_seen =
        std::max({worst_seen, std::abs(ours.losses.policy_loss - pi) / std::max(1.0, std::abs(pi)),
                  std::abs(ours.losses.critic_loss - q) / std::max(1.0, std::abs(q))});
    EXPECT_NEAR(ours.losses.policy_loss, pi, kTolerance * std::max(1.0, std::abs(pi)));
    EXPECT_NEAR(ours.losses.critic_loss, q, kTolerance * std::max(1.0, std::abs(q)));
    // L_π: the policy only
    ExpectGradient(ours.grad_policy, theirs["grad_pi"]["policy"], "policy gradient of L_π");
    for (const char* net : {"q1", "q2", "q1_target", "q2_target"}) {
      EXPECT_TRUE(IsZero(theirs["grad_pi"][net])) << "L_π trained " << net;
    }
    // L_Q: Q1 and Q2 only
    ExpectGradient(ours.grad_q1, theirs["grad_q"]["q1"], "Q1 gradient of L_Q");
    ExpectGradient(ours.grad_q2, theirs["grad_q"]["q2"], "Q2 gradient of L_Q");
    for (const char* net : {"policy", "q1_target", "q2_target"}) {
      EXPECT_TRUE(IsZero(theirs["grad_q"][net])) << "L_Q trained " << net;
    }
  }
  std::printf(
      "compared %zu exported graphs (%s): worst relative difference %.3g (tolerance %.3g)\n",
      cases.size(), what.c_str(), worst_seen, kTolerance);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

TEST(PytorchExportTest, SacFrontAndMutatedGraphsMatchTheInterpreter) {
  std::vector<Case> cases = {{"sac", WarmStart("sac", kDefaultMaxGraphSize, 1)},
                             {"sac_done", WarmStart("sac_done", kDefaultMaxGraphSize, 1)},
                             StopGradientAndTieCase()};
  const std::vector<Case> evolved = EvolvedCases();
  ASSERT_TRUE(std::any_of(evolved.begin(), evolved.end(),
                          [](const Case& c) { return c.name.starts_with("quick_front_"); }))
      << "no front graph in " << METAPG_EXPORT_TESTDATA;
  cases.insert(cases.end(), evolved.begin(), evolved.end());
  std::set<Op> covered;
  for (const Case& c : cases) {
    const std::set<Op> ops = LiveOps(c.graph);
    covered.insert(ops.begin(), ops.end());
  }
  std::set<Op> wanted;
  for (const OpInfo& info : AllOps()) wanted.insert(info.op);
  const std::vector<Case> mutated = MutatedCases("sac", wanted, covered, 40);
  cases.insert(cases.end(), mutated.begin(), mutated.end());
  // every op a continuous graph can hold (graphs for discrete actions: the next test)
  for (Op op : SpaceOps(ActionSpace::kContinuous)) {
    EXPECT_TRUE(covered.count(op)) << "no exported graph exercises " << Info(op).name;
  }
  ExpectPytorchMatchesTheInterpreter(cases, "SAC, sac_done, 1 by hand, " +
                                                std::to_string(evolved.size()) + " evolved, " +
                                                std::to_string(mutated.size()) + " mutated");
}

// A discrete graph where a sampled action index reaches both losses (through log π, Q1 and,
// in L_Q, the critics' parameters), where stop-gradients and ties change gradients, and
// where a [batch] value broadcasts over [batch, actions]:
//   L_π = E[sg(log π(ã|s))·(log π(ã|s) − Q1(s, ã))] + E[max_last(π(·|s)·sg(Q2(s, a)))]
//         + E[log π(a|s)]
//   L_Q = E[(sg(Q1(s, a)) − Q2(s, a))²] + E[min(sg(Q1(s, a)), Q1(s, a))]
//         + E[(Q2(s, ã) − (r + γ·min_last(Qtarg2(s', ·))))²]
Case DiscreteSampleAndTieCase() {
  Graph g = Graph::WithInputs({.done = true, .action_space = ActionSpace::kDiscrete});
  const int dist = g.Add(Op::kActionDist, {In(Op::kPolicy), In(Op::kState)});
  const int sample = g.Add(Op::kSample, {dist});
  const int log_pi = g.Add(Op::kLogProb, {dist, sample});
  const int q1_pi = g.Add(Op::kQValue, {In(Op::kQ1), In(Op::kState), sample});
  const int weighted =
      g.Add(Op::kMul2, {g.Add(Op::kStopGradient, {log_pi}), g.Add(Op::kSub, {log_pi, q1_pi})});
  const int q2 = g.Add(Op::kQValue, {In(Op::kQ2), In(Op::kState), In(Op::kAction)});
  const int per_action =
      g.Add(Op::kMul2, {g.Add(Op::kProbs, {dist}), g.Add(Op::kStopGradient, {q2})});
  const int log_pi_taken = g.Add(Op::kLogProb, {dist, In(Op::kAction)});
  const int policy_loss =
      g.Add(Op::kAdd3, {g.Add(Op::kMeanAll, {weighted}),
                        g.Add(Op::kMeanAll, {g.Add(Op::kMaxLast, {per_action})}),
                        g.Add(Op::kMeanAll, {log_pi_taken})});
  const int q1 = g.Add(Op::kQValue, {In(Op::kQ1), In(Op::kState), In(Op::kAction)});
  const int sg_q1 = g.Add(Op::kStopGradient, {q1});
  const int fit = g.Add(Op::kMeanAll, {g.Add(Op::kSquaredDiff, {sg_q1, q2})});
  const int tie_q = g.Add(Op::kMeanAll, {g.Add(Op::kMin2, {sg_q1, q1})});
  const int next =
      g.Add(Op::kMinLast, {g.Add(Op::kQValues, {In(Op::kQTarget2), In(Op::kNextState)})});
  const int target =
      g.Add(Op::kAdd2, {In(Op::kReward), g.Add(Op::kMul2, {In(Op::kDiscount), next})});
  const int q2_pi = g.Add(Op::kQValue, {In(Op::kQ2), In(Op::kState), sample});
  const int sampled_fit = g.Add(Op::kMeanAll, {g.Add(Op::kSquaredDiff, {q2_pi, target})});
  g.AddOutputs(policy_loss, g.Add(Op::kAdd3, {fit, tie_q, sampled_fit}));
  return {"discrete_samples_and_ties", g};
}

TEST(PytorchExportTest, DiscreteWarmStartsAndMutatedGraphsMatchTheInterpreter) {
  std::vector<Case> cases;
  for (const char* name : {"sac_discrete", "dqn", "dqn_clipped", "dqn_reg"}) {
    cases.push_back({name, WarmStart(name, kDefaultMaxGraphSize, 1)});
  }
  cases.push_back(DiscreteSampleAndTieCase());
  std::set<Op> covered;
  for (const Case& c : cases) {
    ASSERT_EQ(c.graph.action_space(), ActionSpace::kDiscrete) << c.name;
    const std::set<Op> ops = LiveOps(c.graph);
    covered.insert(ops.begin(), ops.end());
  }
  const std::set<Op> wanted = SpaceOps(ActionSpace::kDiscrete);
  const std::vector<Case> mutated = MutatedCases("sac_discrete", wanted, covered, 40);
  cases.insert(cases.end(), mutated.begin(), mutated.end());
  for (Op op : wanted) {
    EXPECT_TRUE(covered.count(op)) << "no exported discrete graph exercises " << Info(op).name;
  }
  ExpectPytorchMatchesTheInterpreter(
      cases, "4 discrete warm starts, 1 by hand, " + std::to_string(mutated.size()) + " mutated");
}

TEST(PytorchExportTest, ExportsTheLiveGraphOnlyAndDeterministically) {
  // two paddings of SAC differ only in nodes that reach no output
  const Graph a = WarmStart("sac", kDefaultMaxGraphSize, 1);
  const Graph b = WarmStart("sac", kDefaultMaxGraphSize, 5);
  ASSERT_NE(a, b);
  const std::string code = ExportPytorch(a, {.source = "sac"});
  EXPECT_EQ(code, ExportPytorch(a, {.source = "sac"}));
  EXPECT_EQ(code, ExportPytorch(b, {.source = "sac"}));
  EXPECT_NE(code.find("NUM_SAMPLES = 2"), std::string::npos);
  EXPECT_NE(code.find("L_π = E[log π(ã_t|s_t) − min(Q1(s_t, ã_t), Q2(s_t, ã_t))]"),
            std::string::npos)
      << "the docstring lacks SAC's policy loss";
}

TEST(PytorchExportTest, OnlyAGraphReadingDoneTakesTheBatchsDones) {
  const std::string sac = ExportPytorch(WarmStart("sac", kDefaultMaxGraphSize, 1));
  EXPECT_EQ(sac.find("done"), std::string::npos) << "a paper graph's module mentions dones";
  const std::string sac_done = ExportPytorch(SacDoneGraph(), {.source = "sac_done"});
  EXPECT_NE(sac_done.find("    done_t = _batch_dones(batch, s_t)\n"), std::string::npos);
  EXPECT_NE(sac_done.find("def _critic_loss(policy, q1, q2, q1_target, q2_target, s_t, s_tp1, "
                          "a_t, r_t, gamma, eps, done_t):"),
            std::string::npos);
  EXPECT_NE(sac_done.find("def _batch_dones(batch, like):"), std::string::npos);
  EXPECT_NE(sac_done.find("\"dones\" (Stable-Baselines3's dones)"), std::string::npos);
  // the docstring prints the canonical form, commuted operands sorted
  EXPECT_NE(sac_done.find("y2 = sg((y1 − y1·d_t)·γ + r_t)"), std::string::npos) << sac_done;
}

TEST(PytorchExportTest, InvalidGraphIsAGraphError) {
  Graph graph = WarmStart("sac", kDefaultMaxGraphSize, 1);
  graph.mutable_nodes()[kNumInputs].inputs = {static_cast<int>(Op::kQ1), 5};  // not a policy
  EXPECT_THROW(ExportPytorch(graph), GraphError);
}

TEST(PytorchExportTest, AnOnPolicyGraphIsRefusedWithOneLine) {
  try {
    ExportPytorch(WarmStart("ppo"), {.source = "ppo"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "ppo: exporting a graph for the on-policy trainer (inputs v, logp_old_t, "
                 "v_old_t, adv_t, ret_t, eps) is not supported; metapg graph export writes "
                 "graphs for the off-policy trainer");
  }
}

TEST(PytorchExportTest, ADiscreteModuleTakesLogitsPerActionCriticsAndIndices) {
  const std::string dqn = ExportPytorch(WarmStart("dqn"), {.source = "dqn"});
  EXPECT_NE(dqn.find("policy(states) -> [batch, n]: the logits of the n actions"),
            std::string::npos);
  EXPECT_NE(dqn.find("q(states) -> [batch, n], each action's value"), std::string::npos);
  EXPECT_NE(dqn.find("    a_t = _action_indices(a_t)\n"), std::string::npos);
  EXPECT_NE(dqn.find("def _q_values(q, states):"), std::string::npos);
  EXPECT_NE(dqn.find("torch.log_softmax(logits.double(), -1)"), std::string::npos);
  // the tanh-Gaussian's text is not in it, nor the continuous interface
  EXPECT_EQ(dqn.find("_ATANH_CLIP"), std::string::npos);
  EXPECT_EQ(dqn.find("q(states, actions)"), std::string::npos);
  EXPECT_NE(dqn.find("L_Q = E[0.5·(r_t + (y1 − y1·d_t)·γ − Q1(s_t, a_t))²]"), std::string::npos)
      << dqn;
  // and a continuous module holds none of the discrete text
  const std::string sac = ExportPytorch(WarmStart("sac"), {.source = "sac"});
  EXPECT_EQ(sac.find("_action_indices"), std::string::npos);
  EXPECT_EQ(sac.find("logits"), std::string::npos);
}

}  // namespace
}  // namespace metapg
