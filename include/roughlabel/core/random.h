// The one deterministic random number generator of the library (SPEC §11: same seed, same
// bytes). std::*_distribution differ between standard libraries, so the transforms are ours:
// uniform from the top 53 bits of std::mt19937_64, normal by Box-Muller on those uniforms.
#pragma once

#include <cstdint>
#include <random>

namespace roughlabel {

// SplitMix64 finaliser: a well-mixed 64-bit hash (used to derive seeds and lattice values).
uint64_t Mix64(uint64_t x);

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  // An independent stream for one part of the simulation (world, IMU, camera, ...), so that
  // changing one noise level does not change the world.
  static Rng Stream(uint64_t seed, uint64_t stream) { return Rng(Mix64(seed * 0x9E37u + stream)); }

  uint64_t Next() { return engine_(); }
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  bool Bernoulli(double p) { return Uniform() < p; }
  double Normal();  // standard normal, Box-Muller
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace roughlabel
