// Pack<L>: L doubles processed in lock-step, the lane type of the batched path.
//
// The closed-loop equations (closed_loop.h) are written once, templated on a scalar-like type T.
// With T = double they are the reference path; with T = Pack<kLanes> one evaluation advances kLanes
// instances. Branches are written as Select(mask, a, b) so both instantiations read the same.
//
// A Pack holds a GCC/Clang vector-extension value (`double __attribute__((vector_size(8 L)))`), so
// every operator is one vector instruction by construction — for L = 8 one zmm register with
// AVX-512, two ymm with AVX2, four xmm with SSE2 — instead of a lane loop that the auto-vectoriser
// may or may not take (it does not, once the loops are inlined into a function as large as the
// controller). Lanes are still read and written as `p.v[i]`. No allocation, no virtual call.
//
// Elementwise transcendental functions of a Pack are this file's own branch-free kernels
// (namespace simd), because std::exp / std::sin per lane stay scalar library calls:
//   Exp     Cody–Waite reduction x = n ln2 + r, |r| ≤ ln2/2 (fdlibm's split of ln 2, exact with or
//           without FMA), Taylor polynomial of degree 13, 2^n assembled in the exponent bits as two
//           factors (so subnormal results and overflow come out as exp's);
//   Log     x = 2^k m with m in [√½, √2), s = (m − 1)/(m + 1), log m = 2 atanh(s) with the minimax
//           polynomial and the compensated sum of fdlibm's e_log.c;
//   SinCos  one reduction by the nearest multiple of π/2 (π/2 in four 33-bit parts, every product
//           exact for |x| < kTrigMaxArg), the fdlibm kernels k_sin.c / k_cos.c on |r| ≤ π/4, the
//           quadrant by selects and sign flips; lanes beyond kTrigMaxArg (or non-finite) take
//           std::sin / std::cos on a cold path;
//   Atan    fdlibm's s_atan.c: the five intervals (split at 7/16, 11/16, 19/16, 39/16) as selects,
//           one division, odd polynomial of degree 23;   Asin(x) = Atan(x / sqrt((1 − x)(1 + x))).
// Measured against glibc over the ranges the closed loop uses (tests/core/fast_math_test.cc):
//   Exp, Log, Sin, Cos, Atan ≤ 1 ulp; Asin ≤ 2 ulp.
// The scalar overloads (T = double, the reference path; ceres::Jet) keep calling std::.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif

namespace ftq {

/// Lanes per block of the batched path: 8 doubles = one AVX-512 register, two AVX2 registers.
inline constexpr int kLanes = 8;

namespace simd {
/// The vector-extension types of L lanes: doubles, and the signed / unsigned 64-bit integers that
/// comparisons produce and bit manipulation uses.
template <int L>
struct VecTypes {
  typedef double D __attribute__((vector_size(8 * L)));
  typedef std::int64_t I __attribute__((vector_size(8 * L)));
  typedef std::uint64_t U __attribute__((vector_size(8 * L)));
};
}  // namespace simd

template <int L>
struct Pack {
  using V = typename simd::VecTypes<L>::D;
  V v;  ///< lane i is v[i]
  static Pack Splat(double x) { return Pack(x); }
  Pack() = default;
  Pack(double x) {  // NOLINT: implicit broadcast keeps the equations readable
    for (int i = 0; i < L; ++i) v[i] = x;
  }
  static Pack Of(V x) {
    Pack p;
    p.v = x;
    return p;
  }
  double& operator[](int i) { return v[i]; }
  double operator[](int i) const { return v[i]; }
};

/// Lane mask: all bits set (true) or zero (false) per lane, as vector compares produce.
template <int L>
struct Mask {
  using V = typename simd::VecTypes<L>::I;
  V v;
  static Mask Of(V x) {
    Mask m;
    m.v = x;
    return m;
  }
};

#define FTQ_PACK_BINOP(op)                                                                   \
  template <int L>                                                                           \
  inline Pack<L> operator op(const Pack<L>& a, const Pack<L>& b) {                           \
    return Pack<L>::Of(a.v op b.v);                                                          \
  }                                                                                          \
  template <int L>                                                                           \
  inline Pack<L> operator op(const Pack<L>& a, double b) {                                   \
    return Pack<L>::Of(a.v op b);                                                            \
  }                                                                                          \
  template <int L>                                                                           \
  inline Pack<L> operator op(double a, const Pack<L>& b) {                                   \
    return Pack<L>::Of(a op b.v);                                                            \
  }                                                                                          \
  template <int L>                                                                           \
  inline Pack<L>& operator op##=(Pack<L>& a, const Pack<L>& b) {                             \
    a.v = a.v op b.v;                                                                        \
    return a;                                                                                \
  }
FTQ_PACK_BINOP(+)
FTQ_PACK_BINOP(-)
FTQ_PACK_BINOP(*)
FTQ_PACK_BINOP(/)
#undef FTQ_PACK_BINOP

template <int L>
inline Pack<L> operator-(const Pack<L>& a) {
  return Pack<L>::Of(-a.v);
}

#define FTQ_PACK_CMP(op)                                                                     \
  template <int L>                                                                           \
  inline Mask<L> operator op(const Pack<L>& a, const Pack<L>& b) {                           \
    return Mask<L>::Of(a.v op b.v);                                                          \
  }                                                                                          \
  template <int L>                                                                           \
  inline Mask<L> operator op(const Pack<L>& a, double b) {                                   \
    return Mask<L>::Of(a.v op b);                                                            \
  }
FTQ_PACK_CMP(<)
FTQ_PACK_CMP(<=)
FTQ_PACK_CMP(>)
FTQ_PACK_CMP(>=)
FTQ_PACK_CMP(==)
FTQ_PACK_CMP(!=)
#undef FTQ_PACK_CMP

template <int L>
inline Mask<L> operator&&(const Mask<L>& a, const Mask<L>& b) {
  return Mask<L>::Of(a.v & b.v);
}
template <int L>
inline Mask<L> operator||(const Mask<L>& a, const Mask<L>& b) {
  return Mask<L>::Of(a.v | b.v);
}
template <int L>
inline Mask<L> operator!(const Mask<L>& a) {
  return Mask<L>::Of(~a.v);
}

/// True when some lane of the mask is set (one test-and-branch for L = 8 with AVX-512).
inline bool AnyLane(bool m) { return m; }
template <int L>
inline bool AnyLane(const Mask<L>& m) {
#if defined(__AVX512F__)
  if constexpr (L == 8) {
    const __m512i x = (__m512i)m.v;
    return _mm512_test_epi64_mask(x, x) != 0;
  }
#endif
#if defined(__AVX__)
  if constexpr (L == 4) {
    const __m256i x = (__m256i)m.v;
    return !_mm256_testz_si256(x, x);
  }
#endif
  std::int64_t any = 0;
  for (int i = 0; i < L; ++i) any |= m.v[i];
  return any != 0;
}

// ---- Select and elementwise functions: one overload set for double, one for Pack. ----
inline double Select(bool m, double a, double b) { return m ? a : b; }
template <int L>
inline Pack<L> Select(const Mask<L>& m, const Pack<L>& a, const Pack<L>& b) {
  return Pack<L>::Of(m.v ? a.v : b.v);
}

/// Mask from a per-lane flag stored as a number (0 = false), for options that vary per instance.
inline bool IsSet(double flag) { return flag != 0.0; }
template <int L>
inline Mask<L> IsSet(const Pack<L>& flag) {
  return flag != 0.0;
}

/// Finite per lane (neither NaN nor ±inf).
inline bool IsFinite(double x) { return std::isfinite(x); }
template <int L>
inline Mask<L> IsFinite(const Pack<L>& x) {
  // |x| ≤ DBL_MAX is false for ±inf and for NaN
  using U = typename simd::VecTypes<L>::U;
  using V = typename Pack<L>::V;
  return Mask<L>::Of((V)((U)x.v & 0x7fffffffffffffffULL) <= std::numeric_limits<double>::max());
}

// ---- branch-free vector kernels ------------------------------------------------------------------
// Templated on the lane count; every statement is a vector operation, selects are `m ? a : b`.
namespace simd {

template <int L> using D = typename VecTypes<L>::D;
template <int L> using I = typename VecTypes<L>::I;
template <int L> using U = typename VecTypes<L>::U;

template <int L> inline U<L> Bits(D<L> x) { return (U<L>)x; }
template <int L> inline D<L> FromBits(U<L> b) { return (D<L>)b; }
template <int L> inline D<L> Broadcast(double x) {
  D<L> r;
  for (int i = 0; i < L; ++i) r[i] = x;
  return r;
}
template <int L> inline D<L> AbsV(D<L> x) { return FromBits<L>(Bits<L>(x) & 0x7fffffffffffffffULL); }

/// Adding then subtracting 1.5·2^52 rounds |y| < 2^51 to the nearest integer; the low bits of the
/// sum are that integer in two's complement.
inline constexpr double kRoundShifter = 0x1.8p52;

/// exp(x); ≤ 1 ulp. exp(−inf) = 0, exp(+inf) = +inf, NaN → NaN, subnormal results as exp's.
template <int L>
inline D<L> Exp(D<L> x) {
  constexpr double kLog2e = 0x1.71547652b82fep0;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // fdlibm: n·kLn2Hi exact for |n| < 2^11
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kMinArg = -746.0;  // exp < 2^-1075: rounds to 0
  constexpr double kMaxArg = 710.0;   // exp > DBL_MAX: overflows to inf
  x = x < kMinArg ? Broadcast<L>(kMinArg) : x;  // NaN fails both compares and passes through
  x = x > kMaxArg ? Broadcast<L>(kMaxArg) : x;
  const D<L> t = x * kLog2e + kRoundShifter;
  const D<L> n = t - kRoundShifter;  // round(x / ln 2)
  const I<L> ni = (I<L>)t - 0x4338000000000000LL;  // bits of t minus bits of the shifter
  const D<L> r = (x - n * kLn2Hi) - n * kLn2Lo;  // |r| ≤ ln2/2 + 2^-40
  // Taylor series of e^r to r^13: truncation r^14/14! < 5e-18 relative on |r| ≤ 0.347.
  D<L> p = r * (1.0 / 6227020800.0) + (1.0 / 479001600.0);  // 1/13!, 1/12!
  p = p * r + (1.0 / 39916800.0);                            // 1/11!
  p = p * r + (1.0 / 3628800.0);
  p = p * r + (1.0 / 362880.0);
  p = p * r + (1.0 / 40320.0);
  p = p * r + (1.0 / 5040.0);
  p = p * r + (1.0 / 720.0);
  p = p * r + (1.0 / 120.0);
  p = p * r + (1.0 / 24.0);
  p = p * r + (1.0 / 6.0);
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^n = 2^n1 · 2^n2 with n1, n2 in [−538, 512]: both factors are normal doubles, and the last
  // product rounds once into the subnormal range or overflows to inf.
  const I<L> n1 = ni >> 1, n2 = ni - n1;
  const D<L> s1 = FromBits<L>((U<L>)(n1 + 1023) << 52);
  const D<L> s2 = FromBits<L>((U<L>)(n2 + 1023) << 52);
  return p * s1 * s2;
}

/// log(x) for x ≥ 0; ≤ 1 ulp. log(0) = −inf, log(+inf) = +inf, log(x < 0) = NaN, NaN → NaN.
template <int L>
inline D<L> Log(D<L> x) {
  // fdlibm e_log.c: ln 2 split so that k·kLn2Hi is exact, and the minimax polynomial R(z),
  // z = s², of log(1 + f) = 2s + s·R(z) − ... with |error| < 2^-58.45.
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kLg1 = 6.666666666666735130e-01, kLg2 = 3.999999999940941908e-01,
                   kLg3 = 2.857142874366239149e-01, kLg4 = 2.222219843214978396e-01,
                   kLg5 = 1.818357216161805012e-01, kLg6 = 1.531383769920937332e-01,
                   kLg7 = 1.479819860511658591e-01;
  constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;  // bits of √½
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const I<L> subnormal = x < 0x1p-1022;  // scaled by 2^54 first (also set for 0 and x < 0)
  const D<L> xs = subnormal ? x * 0x1p54 : x;
  const U<L> bits = Bits<L>(xs);
  // k = exponent of xs relative to √½, so that m = xs / 2^k lies in [√½, √2)
  const I<L> k = (I<L>)(bits - kSqrtHalfBits) >> 52;  // arithmetic shift
  const D<L> m = FromBits<L>(bits - ((U<L>)k << 52));
  const D<L> kd = __builtin_convertvector(k, D<L>) - (subnormal ? Broadcast<L>(54.0) : D<L>{});
  const D<L> f = m - 1.0;
  const D<L> s = f / (2.0 + f);
  const D<L> z = s * s, w = z * z;
  const D<L> t1 = w * (kLg2 + w * (kLg4 + w * kLg6));
  const D<L> t2 = z * (kLg1 + w * (kLg3 + w * (kLg5 + w * kLg7)));
  const D<L> big_r = t2 + t1;
  const D<L> hfsq = 0.5 * f * f;
  D<L> r = kd * kLn2Hi - ((hfsq - (s * (hfsq + big_r) + kd * kLn2Lo)) - f);
  r = x == 0.0 ? Broadcast<L>(-kInf) : r;
  r = x < 0.0 ? Broadcast<L>(std::numeric_limits<double>::quiet_NaN()) : r;
  r = x < kInf ? r : x + x;  // +inf stays inf, NaN stays NaN
  return r;
}

/// |x| up to which SinCos reduces in the vector kernel: q = round(2x/π) < 2^20, so every product
/// q·(part of π/2) below is exact.
inline constexpr double kTrigMaxArg = 1e6;

/// sin(x) and cos(x) for |x| ≤ kTrigMaxArg; ≤ 1 ulp.
template <int L>
inline void SinCos(D<L> x, D<L>& sin_x, D<L>& cos_x) {
  constexpr double k2OverPi = 6.36619772367581382433e-01;
  // fdlibm's π/2 in 33-bit pieces (e_rem_pio2.c: pio2_1, pio2_2, pio2_3, pio2_3t)
  constexpr double kPio2A = 1.57079632673412561417e+00, kPio2B = 6.07710050630396597660e-11,
                   kPio2C = 2.02226624871116645580e-21, kPio2D = 8.47842766036889956997e-32;
  // fdlibm k_sin.c / k_cos.c minimax coefficients on [−π/4, π/4]
  constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                   kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                   kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
  constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                   kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                   kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;
  const D<L> t = x * k2OverPi + kRoundShifter;
  const D<L> q = t - kRoundShifter;  // nearest multiple of π/2
  const U<L> qi = Bits<L>(t) - 0x4338000000000000ULL;
  // r = x − q π/2: the first difference is exact (Sterbenz), the later terms are tiny
  D<L> r = x - q * kPio2A;
  r = r - q * kPio2B;
  r = r - q * kPio2C;
  r = r - q * kPio2D;  // |r| ≤ π/4 (+ rounding)
  const D<L> z = r * r, w = z * z;
  const D<L> sr = kS2 + z * (kS3 + z * kS4) + z * w * (kS5 + z * kS6);
  const D<L> sin_r = r + z * r * (kS1 + z * sr);
  const D<L> cr = z * (kC1 + z * (kC2 + z * kC3)) + w * w * (kC4 + z * (kC5 + z * kC6));
  const D<L> hz = 0.5 * z, one_minus_hz = 1.0 - hz;
  const D<L> cos_r = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * cr);
  // quadrant q mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s)
  const I<L> swap = (I<L>)(qi & 1) != 0;
  const D<L> sv = swap ? cos_r : sin_r;
  const D<L> cv = swap ? sin_r : cos_r;
  sin_x = FromBits<L>(Bits<L>(sv) ^ ((qi & 2) << 62));
  cos_x = FromBits<L>(Bits<L>(cv) ^ (((qi + 1) & 2) << 62));
}

/// atan(x); ≤ 1 ulp. atan(±inf) = ±π/2, NaN → NaN.
template <int L>
inline D<L> Atan(D<L> x) {
  // fdlibm s_atan.c: atan(a) = atan(c) + atan((a − c)/(1 + a c)) with c = 1/2, 1, 3/2, ∞ on the
  // intervals split at 7/16, 11/16, 19/16, 39/16; odd polynomial in the reduced argument.
  constexpr double kAt0 = 3.33333333333329318027e-01, kAt1 = -1.99999999998764832476e-01,
                   kAt2 = 1.42857142725034663711e-01, kAt3 = -1.11111104054623557880e-01,
                   kAt4 = 9.09088713343650656196e-02, kAt5 = -7.69187620504482999495e-02,
                   kAt6 = 6.66107313738753120669e-02, kAt7 = -5.83357013379057348645e-02,
                   kAt8 = 4.97687799461593236017e-02, kAt9 = -3.65315727442169155270e-02,
                   kAt10 = 1.62858201153657823623e-02;
  constexpr double kHi[4] = {4.63647609000806093515e-01, 7.85398163397448278999e-01,
                             9.82793723247329054082e-01, 1.57079632679489655800e+00};
  constexpr double kLo[4] = {2.26987774529616870924e-17, 3.06161699786838301793e-17,
                             1.39033110312309984516e-17, 6.12323399573676603587e-17};
  const D<L> a = AbsV<L>(x);
  const I<L> i0 = a >= 0.4375, i1 = a >= 0.6875, i2 = a >= 1.1875, i3 = a >= 2.4375;
  // reduced argument num/den and atan(c) = hi + lo, chosen by selects
  D<L> num = a, den = Broadcast<L>(1.0), hi = D<L>{}, lo = D<L>{};
  num = i0 ? 2.0 * a - 1.0 : num;
  den = i0 ? 2.0 + a : den;
  hi = i0 ? Broadcast<L>(kHi[0]) : hi;
  lo = i0 ? Broadcast<L>(kLo[0]) : lo;
  num = i1 ? a - 1.0 : num;
  den = i1 ? a + 1.0 : den;
  hi = i1 ? Broadcast<L>(kHi[1]) : hi;
  lo = i1 ? Broadcast<L>(kLo[1]) : lo;
  num = i2 ? a - 1.5 : num;
  den = i2 ? 1.0 + 1.5 * a : den;
  hi = i2 ? Broadcast<L>(kHi[2]) : hi;
  lo = i2 ? Broadcast<L>(kLo[2]) : lo;
  num = i3 ? Broadcast<L>(-1.0) : num;
  den = i3 ? a : den;
  hi = i3 ? Broadcast<L>(kHi[3]) : hi;
  lo = i3 ? Broadcast<L>(kLo[3]) : lo;
  const D<L> y = num / den;
  const D<L> z = y * y, w = z * z;
  const D<L> s1 = z * (kAt0 + w * (kAt2 + w * (kAt4 + w * (kAt6 + w * (kAt8 + w * kAt10)))));
  const D<L> s2 = w * (kAt1 + w * (kAt3 + w * (kAt5 + w * (kAt7 + w * kAt9))));
  const D<L> res = hi - ((y * (s1 + s2) - lo) - y);
  // sign of x on |atan|
  return FromBits<L>(Bits<L>(res) | (Bits<L>(x) & 0x8000000000000000ULL));
}

template <int L>
inline D<L> Sqrt(D<L> x) {
#if defined(__AVX512F__)
  if constexpr (L == 8) return (D<L>)_mm512_maskz_sqrt_pd(0xFF, (__m512d)x);
#endif
#if defined(__AVX__)
  if constexpr (L == 4) return (D<L>)_mm256_sqrt_pd((__m256d)x);
#endif
  for (int i = 0; i < L; ++i) x[i] = std::sqrt(x[i]);
  return x;
}

}  // namespace simd

// ---- elementwise functions of a Pack -------------------------------------------------------------

template <int L>
inline Pack<L> Abs(const Pack<L>& a) {
  return Pack<L>::Of(simd::AbsV<L>(a.v));
}
template <int L>
inline Pack<L> Exp(const Pack<L>& a) {
  return Pack<L>::Of(simd::Exp<L>(a.v));
}
template <int L>
inline Pack<L> Log(const Pack<L>& a) {
  return Pack<L>::Of(simd::Log<L>(a.v));
}
template <int L>
inline Pack<L> Atan(const Pack<L>& a) {
  return Pack<L>::Of(simd::Atan<L>(a.v));
}
/// asin(x) = atan(x / sqrt((1 − x)(1 + x))); asin(±1) = ±π/2 through atan(±inf).
template <int L>
inline Pack<L> Asin(const Pack<L>& a) {
  return Pack<L>::Of(simd::Atan<L>(a.v / simd::Sqrt<L>((1.0 - a.v) * (1.0 + a.v))));
}
template <int L>
inline Pack<L> Sqrt(const Pack<L>& a) {
  return Pack<L>::Of(simd::Sqrt<L>(a.v));
}
template <int L>
inline Pack<L> Tan(const Pack<L>& a) {  // not on the hot path
  Pack<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = std::tan(a.v[i]);
  return r;
}
template <int L>
inline Pack<L> Ceil(const Pack<L>& a) {
#if defined(__AVX512F__)
  if constexpr (L == 8) {
    const __m512d c =
        _mm512_maskz_roundscale_pd(0xFF, (__m512d)a.v, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC);
    return Pack<L>::Of((typename Pack<L>::V)c);
  }
#endif
#if defined(__AVX__)
  if constexpr (L == 4) {
    return Pack<L>::Of((typename Pack<L>::V)_mm256_ceil_pd((__m256d)a.v));
  }
#endif
  Pack<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = std::ceil(a.v[i]);
  return r;
}

/// sin and cos of every lane from one range reduction.
template <int L>
inline void SinCos(const Pack<L>& a, Pack<L>& s, Pack<L>& c) {
  simd::SinCos<L>(a.v, s.v, c.v);
  // huge or non-finite angles: the library's answer (NaN for ±inf and NaN)
  if (AnyLane(!(Abs(a) <= simd::kTrigMaxArg))) [[unlikely]] {
    for (int i = 0; i < L; ++i) {
      if (!(std::fabs(a.v[i]) <= simd::kTrigMaxArg)) {
        s.v[i] = std::sin(a.v[i]);
        c.v[i] = std::cos(a.v[i]);
      }
    }
  }
}
template <int L>
inline Pack<L> Sin(const Pack<L>& a) {
  Pack<L> s, c;
  SinCos(a, s, c);
  return s;
}
template <int L>
inline Pack<L> Cos(const Pack<L>& a) {
  Pack<L> s, c;
  SinCos(a, s, c);
  return c;
}

template <int L>
inline Pack<L> Min(const Pack<L>& a, const Pack<L>& b) {
  return Pack<L>::Of(a.v < b.v ? a.v : b.v);
}
template <int L>
inline Pack<L> Max(const Pack<L>& a, const Pack<L>& b) {
  return Pack<L>::Of(a.v > b.v ? a.v : b.v);
}
/// sign(sgn)·|mag| per lane.
template <int L>
inline Pack<L> CopySign(const Pack<L>& mag, const Pack<L>& sgn) {
  using U = typename simd::VecTypes<L>::U;
  const U r = ((U)mag.v & 0x7fffffffffffffffULL) | ((U)sgn.v & 0x8000000000000000ULL);
  return Pack<L>::Of((typename Pack<L>::V)r);
}

// Scalar counterparts, found by the same unqualified names. Kept as templates over any T that has
// the std:: overloads (double; ceres::Jet through ADL), so the reference path stays autodiff-ready.
template <typename T> inline T Abs(const T& x) { using std::abs; return abs(x); }
template <typename T> inline T Sqrt(const T& x) { using std::sqrt; return sqrt(x); }
template <typename T> inline T Sin(const T& x) { using std::sin; return sin(x); }
template <typename T> inline T Cos(const T& x) { using std::cos; return cos(x); }
template <typename T> inline void SinCos(const T& x, T& s, T& c) {
  using std::cos;
  using std::sin;
  s = sin(x);
  c = cos(x);
}
template <typename T> inline T Tan(const T& x) { using std::tan; return tan(x); }
template <typename T> inline T Atan(const T& x) { using std::atan; return atan(x); }
template <typename T> inline T Asin(const T& x) { using std::asin; return asin(x); }
template <typename T> inline T Exp(const T& x) { using std::exp; return exp(x); }
template <typename T> inline T Log(const T& x) { using std::log; return log(x); }
template <typename T> inline T Ceil(const T& x) { using std::ceil; return ceil(x); }
template <typename T> inline T Min(const T& a, const T& b) { return b < a ? b : a; }
template <typename T> inline T Max(const T& a, const T& b) { return a < b ? b : a; }
inline double CopySign(double mag, double sgn) { return std::copysign(mag, sgn); }
/// Generic fallback (e.g. ceres::Jet): the sign of sgn applied to a non-negative mag.
template <typename T> inline T CopySign(const T& mag, const T& sgn) { return sgn < T(0.0) ? -mag : mag; }

/// Number of lanes of a scalar-like type: 1 for double, L for Pack<L>.
template <typename T> inline constexpr int kLanesOf = 1;
template <int L> inline constexpr int kLanesOf<Pack<L>> = L;

inline double& LaneRef(double& x, int) { return x; }
inline double LaneOf(double x, int) { return x; }
template <int L> inline double& LaneRef(Pack<L>& x, int l) { return x.v[l]; }
template <int L> inline double LaneOf(const Pack<L>& x, int l) { return x.v[l]; }
inline bool LaneOf(bool m, int) { return m; }
template <int L> inline bool LaneOf(const Mask<L>& m, int l) { return m.v[l] != 0; }

}  // namespace ftq
