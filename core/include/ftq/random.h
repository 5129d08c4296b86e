// Counter-based random numbers: every sample's stream is a pure function of (seed, stream index),
// so results are identical whatever the number of threads or MPI ranks and any sample can be
// replayed alone.
#pragma once

#include <cmath>
#include <cstdint>

namespace ftq {

/// SplitMix64's state increment γ (Steele, Lea, Flood 2014).
inline constexpr std::uint64_t kSplitMixGamma = 0x9E3779B97F4A7C15ULL;

/// SplitMix64's output function; U is std::uint64_t or a vector of them (same operations per lane,
/// counter_rng.h).
template <class U>
inline U MixBits(U z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
inline std::uint64_t Mix64(std::uint64_t z) { return MixBits(z + kSplitMixGamma); }

/// The key of stream `stream` under `seed`: the starting state of Rng(seed, stream).
inline std::uint64_t StreamKey(std::uint64_t seed, std::uint64_t stream) {
  return Mix64(seed ^ Mix64(stream + 0x632BE59BD9B4E019ULL));
}

/// The generator of stream `stream` under `seed`: SplitMix64 started at a state derived from both.
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream) : state_(StreamKey(seed, stream)) {}
  std::uint64_t NextU64() {
    state_ += kSplitMixGamma;
    return MixBits(state_);
  }
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal by Box–Muller (one of the pair; the generator is cheap).
  double Normal() {
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace ftq
