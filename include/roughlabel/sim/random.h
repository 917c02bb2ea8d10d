// Lattice noise for the simulator (SPEC §11: same seed, same bytes), on core/random.h's hash.
#pragma once

#include <cstdint>

#include "roughlabel/core/random.h"

namespace roughlabel::sim {

// The one deterministic RNG of the library (core/random.h), by its simulator names.
using ::roughlabel::Mix64;
using ::roughlabel::Rng;

// Value noise in [-1, 1] on an integer lattice of spacing 1, quintic-interpolated: smooth,
// deterministic, and cheap. `seed` selects an independent field.
double ValueNoise(double x, double y, uint64_t seed);
// Fractal sum of `octaves` value-noise layers; the first has wavelength `wavelength_m`, each
// next one half the wavelength and `gain` times the amplitude. Normalised to about [-1, 1].
double FractalNoise(double x, double y, double wavelength_m, int octaves, double gain,
                    uint64_t seed);
// The lattice value itself (white noise per integer cell), in [-1, 1].
double LatticeValue(int64_t ix, int64_t iy, uint64_t seed);

}  // namespace roughlabel::sim
