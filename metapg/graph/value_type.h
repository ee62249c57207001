#pragma once

// The types that flow along a loss graph's edges. Tensors carry a shape class rather than
// concrete sizes: the same graph runs on any batch and any observation or action size.

#include <string>

namespace metapg {

enum class ValueKind { kTensor, kDistribution, kPolicyNetwork, kCriticNetwork };

// Shape classes of tensors: scalar, [batch], [batch, action], [batch, state].
enum class Shape { kScalar, kBatch, kBatchAction, kBatchState };

struct ValueType {
  ValueKind kind = ValueKind::kTensor;
  Shape shape = Shape::kScalar;  // meaningful for tensors only

  static ValueType Tensor(Shape shape) { return {ValueKind::kTensor, shape}; }
  static ValueType Distribution() { return {ValueKind::kDistribution, Shape::kBatchAction}; }
  static ValueType PolicyNetwork() { return {ValueKind::kPolicyNetwork, Shape::kScalar}; }
  static ValueType CriticNetwork() { return {ValueKind::kCriticNetwork, Shape::kScalar}; }

  bool is_tensor() const { return kind == ValueKind::kTensor; }
  bool is_array() const { return is_tensor() && shape != Shape::kScalar; }
  bool is_scalar() const { return is_tensor() && shape == Shape::kScalar; }
  bool operator==(const ValueType&) const = default;
};

// "scalar", "[batch]", "[batch, action]", "[batch, state]", "distribution", "policy network", ...
std::string ToString(ValueType type);

}  // namespace metapg
