#pragma once

// Where the ε of each reparameterized sample comes from. The interpreter asks for one
// buffer per sample node per call, in canonical node order, naming the node by its
// structural key so that a source may tie the noise to the expression rather than to the
// node's position.

#include <cstdint>
#include <span>

#include "metapg/core/rng.h"

namespace metapg {

class NoiseSource {
 public:
  virtual ~NoiseSource() = default;
  virtual void Fill(uint64_t sample_key, std::span<float> noise) = 0;
};

// Fresh N(0, 1) draws from one stream (training).
class StreamNoise : public NoiseSource {
 public:
  explicit StreamNoise(uint64_t seed) : rng_(seed) {}
  void Fill(uint64_t, std::span<float> noise) override {
    for (float& x : noise) x = static_cast<float>(rng_.Normal());
  }

 private:
  Rng rng_;
};

// The same N(0, 1) values on every call for a given key and seed (the functional hash).
class KeyedNoise : public NoiseSource {
 public:
  explicit KeyedNoise(uint64_t seed) : seed_(seed) {}
  void Fill(uint64_t sample_key, std::span<float> noise) override {
    Rng rng(DeriveSeed({seed_, sample_key}));
    for (float& x : noise) x = static_cast<float>(rng.Normal());
  }

 private:
  uint64_t seed_;
};

}  // namespace metapg
