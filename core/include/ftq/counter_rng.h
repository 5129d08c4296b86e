// Counter-based normal deviates for the disturbance and sensor-noise processes: draw n of stream
// (seed, stream) is a pure function of (seed, stream, n), computed for every lane of a block at
// once with vector integer and floating-point arithmetic.
//
// Uniform bits. SplitMix64 (Steele, Lea, Flood 2014) is counter-based by construction: its n-th
// output is Mix(s0 + n·γ), γ = 0x9E3779B97F4A7C15, Mix the bijective finaliser. The stream key
// s0 = StreamKey(seed, stream) is the starting state of ftq::Rng(seed, stream), so
//     UniformBits(StreamKey(seed, stream), n) == Rng(seed, stream) after n + 1 NextU64() calls
// (tests/core/counter_rng_test.cc). Streams of different keys are the same 2^64-periodic sequence
// at offsets (s0 − s0')/γ mod 2^64, distinct and pseudo-random: two of the ~10^4 streams of a study
// overlap within their draws (2·10^6 counters each for a 50-s flight) with probability ≈ 10^-5.
//
// Open uniforms. u = (k + ½)·2^-52 from the top 52 bits k: exactly representable, in (0, 1), never
// 0 or 1 (so log u is finite), no branch.
//
// Normals. Box–Muller on the pair of uniforms of counters 2p and 2p + 1:
//     r = sqrt(−2 ln u1),  (z0, z1) = (r cos 2π(u2 − ½), r sin 2π(u2 − ½)).
// ln, sin and cos are the project's vector kernels (pack.h: simd::Log, simd::SinCos, ≤ 1 ulp on
// this range); the scalar path runs the same kernels on a one-lane vector, and the build contracts
// no floating-point expression (-std=c++20, -ffp-contract=off), so a lane of a Pack and the double
// of the reference path are the same bits. Tails: u1 ≥ 2^-53 bounds |z| ≤ sqrt(106 ln 2) = 8.57.
//
// Cost per pair and lane: 4 64-bit multiplies, 1 log, 1 sincos, 1 sqrt, all lane-parallel.
#pragma once

#include <cstdint>

#include "ftq/pack.h"
#include "ftq/random.h"

namespace ftq::crng {

/// 64 uniform bits of counter n of the stream with key `key`.
template <class U>
inline U UniformBits(U key, std::uint64_t n) {
  return MixBits(key + (n + 1) * kSplitMixGamma);
}

namespace detail {

template <int W>
inline simd::D<W> OpenUniform(simd::U<W> bits) {
  // 1 + k·2^-52 minus (1 − 2^-53): exact (Sterbenz), (k + ½)·2^-52
  const simd::D<W> one_plus = simd::FromBits<W>((bits >> 12) | 0x3FF0000000000000ULL);
  return one_plus - (1.0 - 0x1p-53);
}

/// Box–Muller on one native vector of keys: deviates 2p and 2p + 1 of each lane's stream.
template <int W>
inline void NormalPairV(simd::U<W> key, std::uint64_t p, simd::D<W>& z0, simd::D<W>& z1) {
  constexpr double kTwoPi = 6.283185307179586;
  const simd::D<W> u1 = OpenUniform<W>(UniformBits(key, 2 * p));
  const simd::D<W> u2 = OpenUniform<W>(UniformBits(key, 2 * p + 1));
  const simd::D<W> r = simd::SqrtV<W>(-2.0 * simd::Log<W>(u1));
  simd::D<W> s, c;
  simd::SinCos<W>(kTwoPi * (u2 - 0.5), s, c);  // |angle| < π: the kernel's 1-ulp range
  z0 = r * c;
  z1 = r * s;
}

}  // namespace detail

/// Stream keys of the lanes of T: one std::uint64_t for double, one per lane for Pack<L>.
template <class T>
struct LaneKeys {
  std::uint64_t c = 0;
  void Set(int, std::uint64_t key) { c = key; }
  std::uint64_t Get(int) const { return c; }
};
template <int L>
struct LaneKeys<Pack<L>> {
  using P = Pack<L>;
  simd::U<P::kW> c[P::kN];
  void Set(int lane, std::uint64_t key) { c[lane / P::kW][lane % P::kW] = key; }
  std::uint64_t Get(int lane) const { return c[lane / P::kW][lane % P::kW]; }
};

/// Normal deviates 2p and 2p + 1 of every lane's stream.
inline void NormalPair(const LaneKeys<double>& keys, std::uint64_t p, double& z0, double& z1) {
  simd::U<1> k{keys.c};
  simd::D<1> a, b;
  detail::NormalPairV<1>(k, p, a, b);
  z0 = a[0];
  z1 = b[0];
}
template <int L>
inline void NormalPair(const LaneKeys<Pack<L>>& keys, std::uint64_t p, Pack<L>& z0, Pack<L>& z1) {
  for (int k = 0; k < Pack<L>::kN; ++k) {
    detail::NormalPairV<Pack<L>::kW>(keys.c[k], p, z0.c[k], z1.c[k]);
  }
}

/// Normal deviate j of the stream with key `key` (j even: the cosine of pair j/2, odd: the sine).
inline double Normal(std::uint64_t key, std::uint64_t j) {
  double z0, z1;
  NormalPair(LaneKeys<double>{key}, j / 2, z0, z1);
  return j % 2 == 0 ? z0 : z1;
}

}  // namespace ftq::crng
