#pragma once

// Deterministic random numbers. Every random component takes an Rng explicitly; streams are
// derived from named components (experiment seed, graph hash, seed index, purpose) so that
// results never depend on thread or process scheduling. The generator and the
// distributions are our own, so the same seed gives the same numbers with any standard
// library.

#include <cstdint>
#include <initializer_list>
#include <string_view>

namespace metapg {

// SplitMix64 finalizer: a bijective 64-bit mixer.
uint64_t Mix64(uint64_t x);

// Stable 64-bit hash of a string (FNV-1a followed by Mix64).
uint64_t HashString(std::string_view text);

// Combines components into one seed; order matters.
uint64_t DeriveSeed(std::initializer_list<uint64_t> components);

// xoshiro256** seeded through SplitMix64.
class Rng {
 public:
  explicit Rng(uint64_t seed);

  uint64_t NextU64();
  // Uniform in [0, 1).
  double Uniform();
  // Uniform in [low, high).
  double Uniform(double low, double high);
  // Uniform integer in [0, n), n > 0, without modulo bias.
  uint64_t UniformInt(uint64_t n);
  // Standard normal (Box-Muller, both values used).
  double Normal();
  bool Bernoulli(double p) { return Uniform() < p; }

 private:
  uint64_t state_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace metapg
