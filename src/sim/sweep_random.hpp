#pragma once
// Random numbers of a sweep, defined bit for bit here rather than by the standard library's
// distributions (whose outputs differ between implementations): the same seed gives the same
// points on every machine and compiler.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace enmpc::sim {

// SplitMix64 (Steele, Lea & Flood 2014): a tiny generator with a full 2^64 period whose
// streams for different seeds are independent enough for sampling designs.
class SweepRandom {
 public:
  explicit SweepRandom(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in (0, 1): for logarithms.
  double open_uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }
  // Standard normal by Box-Muller (one of the pair; the other is dropped so that each call
  // consumes exactly two draws).
  double normal() {
    const double r = std::sqrt(-2.0 * std::log(open_uniform()));
    return r * std::cos(2.0 * std::numbers::pi * uniform());
  }
  // Uniform integer in [0, n), n > 0; the modulo bias (below n / 2^64) is irrelevant to a
  // sampling design.
  std::uint64_t below(std::uint64_t n) { return next() % n; }

 private:
  std::uint64_t state_;
};

// A seed for stream `index` of a sweep seeded with `seed`: samples can be drawn in any order.
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t index) {
  SweepRandom mix(seed ^ (0xd1b54a32d192ed03ULL * (index + 1)));
  return mix.next();
}

}  // namespace enmpc::sim
