// Native vector registers of the batched path and the branch-free building blocks of its
// elementwise kernels (bit access, sign, min/max, FMA, sqrt, integer conversion, Horner, ceil).
// D<W>, I<W>, U<W> are W doubles / signed / unsigned 64-bit integers in one register (GCC/Clang
// vector extensions); every function here is a few vector instructions, no lane loop.
// The kernels built on them: simd/exp_log.h, simd/trig.h; the lane type that uses them: pack.h.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif

namespace ftq::simd {

/// Doubles per native vector register of the target.
#if defined(__AVX512F__)
inline constexpr int kNativeLanes = 8;
#elif defined(__AVX__)
inline constexpr int kNativeLanes = 4;
#else
inline constexpr int kNativeLanes = 2;
#endif

/// Vector-extension types of W lanes: doubles, and the signed / unsigned 64-bit integers that
/// comparisons produce and bit manipulation uses.
template <int W>
struct VecTypes {
  typedef double D __attribute__((vector_size(8 * W)));
  typedef std::int64_t I __attribute__((vector_size(8 * W)));
  typedef std::uint64_t U __attribute__((vector_size(8 * W)));
};

template <int W> using D = typename VecTypes<W>::D;
template <int W> using I = typename VecTypes<W>::I;
template <int W> using U = typename VecTypes<W>::U;

template <int W> inline U<W> Bits(D<W> x) { return (U<W>)x; }
template <int W> inline D<W> FromBits(U<W> b) { return (D<W>)b; }
template <int W> inline D<W> Broadcast(double x) {
  D<W> r;
  for (int i = 0; i < W; ++i) r[i] = x;
  return r;
}
inline constexpr std::uint64_t kSignBit = 0x8000000000000000ULL;
template <int W> inline D<W> AbsV(D<W> x) { return FromBits<W>(Bits<W>(x) & ~kSignBit); }
/// |mag| with the sign of sgn.
template <int W> inline D<W> CopySignV(D<W> mag, D<W> sgn) {
  return FromBits<W>((Bits<W>(mag) & ~kSignBit) | (Bits<W>(sgn) & kSignBit));
}
/// a < b ? a : b and a > b ? a : b (NaN in a gives b: the vminpd / vmaxpd convention).
template <int W> inline D<W> MinV(D<W> a, D<W> b) { return a < b ? a : b; }
template <int W> inline D<W> MaxV(D<W> a, D<W> b) { return a > b ? a : b; }

/// a·b + c with one rounding where the target has FMA (the exact product error of SigPowPair
/// needs it; without FMA the error term is 0 and the result as accurate as exp(a·log|x|)).
template <int W>
inline D<W> FmaV(D<W> a, D<W> b, D<W> c) {
#if defined(__AVX512F__)
  if constexpr (W == 8) return (D<W>)_mm512_fmadd_pd((__m512d)a, (__m512d)b, (__m512d)c);
#endif
#if defined(__FMA__)
  if constexpr (W == 4) return (D<W>)_mm256_fmadd_pd((__m256d)a, (__m256d)b, (__m256d)c);
  if constexpr (W == 2) return (D<W>)_mm_fmadd_pd((__m128d)a, (__m128d)b, (__m128d)c);
#endif
  return a * b + c;
}

template <int W>
inline D<W> SqrtV(D<W> x) {
#if defined(__AVX512F__)
  if constexpr (W == 8) return (D<W>)_mm512_maskz_sqrt_pd(0xFF, (__m512d)x);
#endif
#if defined(__AVX__)
  if constexpr (W == 4) return (D<W>)_mm256_sqrt_pd((__m256d)x);
#endif
  for (int i = 0; i < W; ++i) x[i] = std::sqrt(x[i]);
  return x;
}

/// Adding then subtracting 1.5·2^52 rounds |y| < 2^51 to the nearest integer; the low bits of the
/// sum are that integer in two's complement.
inline constexpr double kRoundShifter = 0x1.8p52;
inline constexpr std::int64_t kRoundShifterBits = 0x4338000000000000LL;

/// Integers |k| < 2^51 to double: one vcvtqq2pd with AVX-512DQ, else through the shifter's bits
/// (AVX2 has no 64-bit integer conversion).
template <int W>
inline D<W> ToDouble(I<W> k) {
#if defined(__AVX512DQ__)
  if constexpr (W == 8) return __builtin_convertvector(k, D<W>);
#endif
  return FromBits<W>((U<W>)k + static_cast<std::uint64_t>(kRoundShifterBits)) - kRoundShifter;
}

/// c[0] + x (c[1] + x (c[2] + ...)) by Horner's rule (fused multiply-adds with -ffp-contract).
template <int W, std::size_t N>
inline D<W> Horner(D<W> x, const double (&c)[N]) {
  D<W> p = x * c[N - 1] + c[N - 2];
  for (std::size_t i = N - 2; i-- > 0;) p = p * x + c[i];
  return p;
}

template <int W>
inline D<W> CeilV(D<W> x) {
#if defined(__AVX512F__)
  if constexpr (W == 8) {
    return (D<W>)_mm512_maskz_roundscale_pd(0xFF, (__m512d)x, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC);
  }
#endif
#if defined(__AVX__)
  if constexpr (W == 4) return (D<W>)_mm256_ceil_pd((__m256d)x);
#endif
  for (int i = 0; i < W; ++i) x[i] = std::ceil(x[i]);
  return x;
}

}  // namespace ftq::simd
