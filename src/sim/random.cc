#include "roughlabel/sim/random.h"

#include <cmath>

namespace roughlabel::sim {

uint64_t Mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller: u1 in (0, 1] so that log(u1) is finite.
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * M_PI * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

double LatticeValue(int64_t ix, int64_t iy, uint64_t seed) {
  const uint64_t h = Mix64(Mix64(static_cast<uint64_t>(ix) ^ (seed << 1)) ^
                           (static_cast<uint64_t>(iy) * 0xD6E8FEB86659FD93ULL));
  return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
}

namespace {
inline double Quintic(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
}  // namespace

double ValueNoise(double x, double y, uint64_t seed) {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const int64_t ix = static_cast<int64_t>(fx);
  const int64_t iy = static_cast<int64_t>(fy);
  const double sx = Quintic(x - fx);
  const double sy = Quintic(y - fy);
  const double v00 = LatticeValue(ix, iy, seed);
  const double v10 = LatticeValue(ix + 1, iy, seed);
  const double v01 = LatticeValue(ix, iy + 1, seed);
  const double v11 = LatticeValue(ix + 1, iy + 1, seed);
  const double a = v00 + sx * (v10 - v00);
  const double b = v01 + sx * (v11 - v01);
  return a + sy * (b - a);
}

double FractalNoise(double x, double y, double wavelength_m, int octaves, double gain,
                    uint64_t seed) {
  double sum = 0.0;
  double norm = 0.0;
  double amplitude = 1.0;
  double frequency = 1.0 / wavelength_m;
  for (int i = 0; i < octaves; ++i) {
    // Offsets decorrelate the octaves' lattices.
    sum += amplitude * ValueNoise(x * frequency + 17.3 * i, y * frequency - 9.1 * i, seed + i);
    norm += amplitude;
    amplitude *= gain;
    frequency *= 2.0;
  }
  return norm > 0.0 ? sum / norm : 0.0;
}

}  // namespace roughlabel::sim
