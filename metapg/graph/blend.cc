#include "metapg/graph/blend.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "metapg/graph/graph_inputs.h"

namespace metapg {

BlendWeight ParseBlendWeight(std::string_view text) {
  const std::string s(text);
  char* end = nullptr;
  const double w = std::strtod(s.c_str(), &end);
  const int denominator = 1 << kMaxBlendLog2Denominator;
  const double scaled = w * denominator;
  if (s.empty() || end != s.c_str() + s.size() || !(w >= 0.0 && w <= 1.0) ||
      scaled != std::floor(scaled)) {
    throw InputError("blend weight '" + s +
                     "': expected a number in [0, 1] that is a multiple of 1/16 (0, 0.0625, "
                     "..., 0.25, 0.5, 1): the language scales by exact halvings only");
  }
  BlendWeight weight{static_cast<int>(scaled), kMaxBlendLog2Denominator};
  while (weight.log2_denominator > 0 && weight.numerator % 2 == 0) {
    weight.numerator /= 2;
    --weight.log2_denominator;
  }
  return weight;
}

std::string ToString(const BlendWeight& weight) {
  std::string text = std::to_string(weight.value());
  while (text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  return text;
}

namespace {

// Appends `source`'s operation nodes to `out` with inputs shared; returns, per node of
// `source`, its index in `out`.
std::vector<int> AppendOperations(const Graph& source, Graph& out) {
  std::vector<int> at(source.size(), -1);
  for (int i = 0; i < source.num_inputs(); ++i) at[i] = out.input_index(source.node(i).op);
  for (int i = source.num_inputs(); i < source.policy_loss_index(); ++i) {
    std::vector<int> inputs;
    for (int j : source.node(i).inputs) inputs.push_back(at[j]);
    at[i] = out.Add(source.node(i).op, std::move(inputs));
  }
  return at;
}

// k / 2^m · x as a sum of x's halvings (k > 0); the halvings are shared by both terms' bits.
int Scaled(Graph& g, int x, int k, int m) {
  std::vector<int> halvings = {x};  // halvings[j] = x / 2^j
  for (int j = 1; j <= m; ++j) halvings.push_back(g.Add(Op::kScale0p5, {halvings.back()}));
  int sum = -1;
  for (int bit = 0; bit <= m; ++bit) {
    if (((k >> bit) & 1) == 0) continue;
    const int term = halvings[m - bit];
    sum = sum < 0 ? term : g.Add(Op::kAdd2, {sum, term});
  }
  return sum;
}

int Mix(Graph& g, int loss_a, int loss_b, const BlendWeight& w) {
  const int whole = 1 << w.log2_denominator;
  if (w.numerator == whole) return loss_a;
  if (w.numerator == 0) return loss_b;
  return g.Add(Op::kAdd2, {Scaled(g, loss_a, w.numerator, w.log2_denominator),
                           Scaled(g, loss_b, whole - w.numerator, w.log2_denominator)});
}

}  // namespace

Graph BlendGraphs(const Graph& a, const Graph& b, const BlendWeight& weight) {
  Validate(a);
  Validate(b);
  if (a.action_space() != b.action_space()) {
    throw GraphError("a graph for " + std::string(ToString(a.action_space())) +
                     " actions cannot be blended with one for " +
                     std::string(ToString(b.action_space())) + " actions");
  }
  // the optional inputs either holds; anything else the inputs describe must agree
  GraphInputs inputs = a.inputs(), other = b.inputs();
  inputs.done = other.done = false;
  if (!(inputs == other)) {
    throw GraphError("blend: A and B are typed for different tasks (" + ToString(a.inputs()) +
                     " / " + ToString(b.inputs()) + ")");
  }
  inputs.done = a.inputs().done || b.inputs().done;
  inputs.action_space = a.action_space();
  Graph out = Graph::WithInputs(inputs);
  const std::vector<int> at_a = AppendOperations(a, out);
  const std::vector<int> at_b = AppendOperations(b, out);
  auto source = [](const Graph& g, int output) { return g.node(output).inputs[0]; };
  const int policy = Mix(out, at_a[source(a, a.policy_loss_index())],
                         at_b[source(b, b.policy_loss_index())], weight);
  const int critic = Mix(out, at_a[source(a, a.critic_loss_index())],
                         at_b[source(b, b.critic_loss_index())], weight);
  out.AddOutputs(policy, critic);
  Graph pruned = Prune(out);
  Validate(pruned);
  return pruned;
}

}  // namespace metapg
