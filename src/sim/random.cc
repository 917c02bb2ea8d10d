#include "roughlabel/sim/random.h"

#include <cmath>

namespace roughlabel::sim {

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
