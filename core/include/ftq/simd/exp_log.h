// Exponential and logarithm kernels on one native register (see simd/vector.h):
//   Exp      Cody–Waite x = n ln2 + r, |r| ≤ ln2/2 (fdlibm's split of ln 2), degree-11 polynomial
//            (Chebyshev fit, 1.6e-17 relative), 2^n in the exponent bits as two factors so that
//            subnormal results and overflow come out as exp's;  ExpFinite: the same without the
//            special cases, for arguments whose result is a normal number;
//   Log      fdlibm's e_log.c: x = 2^k m, m in [√½, √2), s = (m − 1)/(m + 1), minimax in s²;
//   SigPowPair  sign(x)|x|^a and sign(x)|x|^b from one log2 (16-entry table of 1/c and log2 c,
//            |r| ≤ 0.031, degree-9 polynomial) and two exp2 (degree-11 polynomial on |f| ≤ 1/2);
//            log2|x| and y = a·log2|x| are carried as double-doubles (Fast2Sum, FMA product
//            error), so the result does not lose the |y|·2^-53 that exp(a·log|x|) loses.
// Accuracy against glibc (tests/core/fast_math_test.cc measures it): Exp, ExpFinite, Log ≤ 1 ulp;
// SigPowPair ≤ 1 ulp against pow (with FMA; without it ≤ (2 + 0.7·|a·log2|x||) ulp); it saturates
// near the ends of the normal range: |x|^a below 2^-1021 returns about 2^-1021 (or 0 for
// |x| < 2^-1022), above 2^1022 about 2^1022 instead of inf; ±inf and NaN pass; exponents a, b < 21.
#pragma once

#include <cstdint>
#include <limits>

#include "ftq/simd/vector.h"

namespace ftq::simd {

/// fdlibm's split of ln 2: n·kLn2Hi is exact for |n| < 2^11.
inline constexpr double kLn2Hi = 6.93147180369123816490e-01;
inline constexpr double kLn2Lo = 1.90821492927058770002e-10;

/// e^r − 1 − r = r² q(r) on |r| ≤ ln2/2: Chebyshev fit of degree 11 in total, 1.6e-17 relative.
template <int W>
inline D<W> ExpPoly(D<W> r) {
  static constexpr double kQ[] = {5.0000000000000011e-01, 1.6666666666666669e-01,
                                  4.1666666666624164e-02, 8.3333333333300650e-03,
                                  1.3888888917196719e-03, 1.9841269863040545e-04,
                                  2.4801521322368692e-05, 2.7557268480310024e-06,
                                  2.7620075879983367e-07, 2.5100375832561234e-08};
  return (r * r) * Horner<W>(r, kQ) + r + 1.0;
}

/// Cody–Waite reduction x = n ln2 + r: n (as integer and double) and r, |r| ≤ ln2/2 + 2^-40.
template <int W>
inline void ExpReduce(D<W> x, I<W>& n, D<W>& r) {
  constexpr double kLog2e = 0x1.71547652b82fep0;
  const D<W> t = x * kLog2e + kRoundShifter;
  const D<W> nd = t - kRoundShifter;
  n = (I<W>)t - kRoundShifterBits;
  r = (x - nd * kLn2Hi) - nd * kLn2Lo;
}

/// exp(x) for |x| ≤ 708 (a normal result); ≤ 1 ulp. No special values: the caller guarantees
/// the range (outside it the exponent bits wrap).
template <int W>
inline D<W> ExpFinite(D<W> x) {
  I<W> n;
  D<W> r;
  ExpReduce<W>(x, n, r);
  return FromBits<W>(Bits<W>(ExpPoly<W>(r)) + ((U<W>)n << 52));
}

/// exp(x); ≤ 1 ulp. exp(−inf) = 0, exp(+inf) = +inf, NaN → NaN, subnormal results as exp's.
template <int W>
inline D<W> Exp(D<W> x) {
  constexpr double kMinArg = -746.0;  // exp < 2^-1075: rounds to 0
  constexpr double kMaxArg = 710.0;   // exp > DBL_MAX: overflows to inf
  x = x < kMinArg ? Broadcast<W>(kMinArg) : x;  // NaN fails both compares and passes through
  x = x > kMaxArg ? Broadcast<W>(kMaxArg) : x;
  I<W> n;
  D<W> r;
  ExpReduce<W>(x, n, r);
  // 2^n = 2^n1 · 2^n2 with n1, n2 in [−538, 512]: both factors are normal doubles, and the last
  // product rounds once into the subnormal range or overflows to inf.
  const I<W> n1 = n >> 1, n2 = n - n1;
  const D<W> s1 = FromBits<W>((U<W>)(n1 + 1023) << 52);
  const D<W> s2 = FromBits<W>((U<W>)(n2 + 1023) << 52);
  return ExpPoly<W>(r) * s1 * s2;
}

/// 2^(y + y_lo) for y + y_lo in [−1022, 1023] and |y_lo| < 1 (the low part of a double-double
/// exponent); ≤ 1 ulp. No special values (the caller clamps).
template <int W>
inline D<W> Exp2Finite(D<W> y, D<W> y_lo = D<W>{}) {
  const D<W> t = (y + y_lo) + kRoundShifter;
  const D<W> nd = t - kRoundShifter;  // round(y + y_lo)
  const I<W> n = (I<W>)t - kRoundShifterBits;
  const D<W> f = (y - nd) + y_lo;  // y − nd is exact (Sterbenz), |f| ≤ 1/2 + 2^-52
  // 2^f = 1 + f q(f): Chebyshev fit of degree 11, 2.0e-17 relative
  static constexpr double kQ[] = {6.9314718055994530e-01, 2.4022650695910097e-01,
                                  5.5504108664821600e-02, 9.6181291076068880e-03,
                                  1.3333558146416936e-03, 1.5403530441736050e-04,
                                  1.5252733829836120e-05, 1.3215442587921690e-06,
                                  1.0178062445845774e-07, 7.0725859492692230e-09,
                                  4.4549605981865186e-10};
  return FromBits<W>(Bits<W>(f * Horner<W>(f, kQ) + 1.0) + ((U<W>)n << 52));
}

/// The table of Log2Finite: for the 16 subintervals of [0.6875, 1.375) (width 1/32 below 1,
/// 1/16 above), 1/c of the midpoint c rounded to double and −log2 of that double.
inline constexpr double kLog2InvC[16] = {
    1.4222222222222223, 1.3617021276595744, 1.3061224489795917, 1.2549019607843137,
    1.2075471698113207, 1.1636363636363636, 1.1228070175438596, 1.0847457627118644,
    1.0491803278688525, 1.0158730158730158, 0.9696969696969697, 0.9142857142857143,
    0.8648648648648649, 0.8205128205128205, 0.7804878048780488, 0.7441860465116279};
inline constexpr double kLog2C[16] = {
    -0.5081469036703253,  -0.4454111483223626,  -0.38529015588479165, -0.3275746580285044,
    -0.27207954543680074, -0.21864028647534034, -0.16710998583525824, -0.11735695063815874,
    -0.06926266243711379, -0.02272007650008345, 0.044394119358453395, 0.1292830169449665,
    0.2094533656289497,   0.28540221886224837,  0.3575520046180836,   0.42626475470209796};

/// table[i] per lane, i in [0, 16).
template <int W>
inline D<W> Lookup16(const double (&table)[16], U<W> i) {
#if defined(__AVX512F__)
  if constexpr (W == 8) {
    const __m512d lo = _mm512_loadu_pd(table), hi = _mm512_loadu_pd(table + 8);
    return (D<W>)_mm512_permutex2var_pd(lo, (__m512i)i, hi);
  }
#endif
#if defined(__AVX2__)
  if constexpr (W == 4) return (D<W>)_mm256_i64gather_pd(table, (__m256i)i, 8);
#endif
  D<W> r;
  for (int l = 0; l < W; ++l) r[l] = table[i[l]];
  return r;
}

/// log2(x) = hi + lo for a normal positive finite x, hi = k + log2 c and |lo| ≤ 0.0461 (the
/// polynomial part): the double-double the exponent y = a·log2 x of SigPowPair is formed from.
/// Absolute error of hi + lo ≤ 2^-54. Not a general log2 (no special values).
template <int W>
inline void Log2Finite(D<W> x, D<W>& hi, D<W>& lo) {
  constexpr std::uint64_t kOffset = 0x3fe6000000000000ULL;  // z = x / 2^k lands in [0.6875, 1.375)
  const U<W> ix = Bits<W>(x);
  const U<W> tmp = ix - kOffset;
  const I<W> k = (I<W>)tmp >> 52;                        // arithmetic shift
  const U<W> i = (tmp >> 48) & 15;                       // subinterval of z
  const D<W> z = FromBits<W>(ix - (tmp & (0xfffULL << 52)));
  const D<W> r = FmaV<W>(z, Lookup16<W>(kLog2InvC, i), Broadcast<W>(-1.0));  // |r| ≤ 0.0313
  // log2(1 + r) = r q(r): Chebyshev fit of degree 9, 2.6e-17 relative
  static constexpr double kQ[] = {1.4426950408889634,  -0.721347520444477,  0.48089834696298356,
                                  -0.3606737602859429, 0.2885390082357052,  -0.24044893943873596,
                                  0.20609907878414982, -0.1806552835968596, 0.1605889121587659};
  const D<W> q = Horner<W>(r, kQ);
  // k + log2 c as hi + error (Fast2Sum: |k| ≥ |log2 c| or k = 0), the polynomial into the low part
  const D<W> kd = ToDouble<W>(k);
  const D<W> logc = Lookup16<W>(kLog2C, i);
  // hi does not wait for the polynomial, so the exp2 reductions that follow start early
  hi = kd + logc;
  lo = ((kd - hi) + logc) + r * q;
}

/// sign(x)|x|^a and sign(x)|x|^b (a, b > 0) from one log2 and two exp2. See the header comment
/// for the accuracy and the saturation outside the normal range.
template <int W>
inline void SigPowPair(D<W> x, D<W> a, D<W> b, D<W>& sig_a, D<W>& sig_b) {
  constexpr double kTiny = 0x1p-1022;  // smallest normal
  const D<W> ax = AbsV<W>(x);
  D<W> l_hi, l_lo;
  Log2Finite<W>(MaxV<W>(ax, Broadcast<W>(kTiny)), l_hi, l_lo);  // NaN → kTiny, fixed below
  // |a·l_lo| < 1 for a < 21 (|l_lo| ≤ 0.0461), so clamping the high part to [−1021, 1022] keeps
  // y_hi + y_lo inside Exp2Finite's range
  const D<W> lo = Broadcast<W>(-1021.0), hi = Broadcast<W>(1022.0);
  // y = a·(l_hi + l_lo) as y_hi + y_lo: the product's rounding error exactly by FMA
  const D<W> ya = a * l_hi, yb = b * l_hi;
  const D<W> ya_lo = FmaV<W>(a, l_hi, -ya) + a * l_lo;
  const D<W> yb_lo = FmaV<W>(b, l_hi, -yb) + b * l_lo;
  D<W> ea = Exp2Finite<W>(MinV<W>(MaxV<W>(ya, lo), hi), ya_lo);
  D<W> eb = Exp2Finite<W>(MinV<W>(MaxV<W>(yb, lo), hi), yb_lo);
  // 0 and subnormal |x| give 0; ±inf and NaN pass through as |x|
  const I<W> special = ~((ax >= kTiny) & (ax <= std::numeric_limits<double>::max()));
  const D<W> repl = ax < kTiny ? D<W>{} : ax;
  ea = special ? repl : ea;
  eb = special ? repl : eb;
  sig_a = CopySignV<W>(ea, x);
  sig_b = CopySignV<W>(eb, x);
}

/// log(x) for x ≥ 0; ≤ 1 ulp. log(0) = −inf, log(+inf) = +inf, log(x < 0) = NaN, NaN → NaN.
template <int W>
inline D<W> Log(D<W> x) {
  // fdlibm e_log.c: the minimax polynomial R(z), z = s², of log(1 + f) = 2s + s·R(z) − ... with
  // |error| < 2^-58.45.
  constexpr double kLg1 = 6.666666666666735130e-01, kLg2 = 3.999999999940941908e-01,
                   kLg3 = 2.857142874366239149e-01, kLg4 = 2.222219843214978396e-01,
                   kLg5 = 1.818357216161805012e-01, kLg6 = 1.531383769920937332e-01,
                   kLg7 = 1.479819860511658591e-01;
  constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;  // bits of √½
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const I<W> subnormal = x < 0x1p-1022;  // scaled by 2^54 first (also set for 0 and x < 0)
  const D<W> xs = subnormal ? x * 0x1p54 : x;
  const U<W> bits = Bits<W>(xs);
  // k = exponent of xs relative to √½, so that m = xs / 2^k lies in [√½, √2)
  const I<W> k = (I<W>)(bits - kSqrtHalfBits) >> 52;  // arithmetic shift
  const D<W> m = FromBits<W>(bits - ((U<W>)k << 52));
  const D<W> kd = ToDouble<W>(k) - (subnormal ? Broadcast<W>(54.0) : D<W>{});
  const D<W> f = m - 1.0;
  const D<W> s = f / (2.0 + f);
  const D<W> z = s * s, w = z * z;
  const D<W> t1 = w * (kLg2 + w * (kLg4 + w * kLg6));
  const D<W> t2 = z * (kLg1 + w * (kLg3 + w * (kLg5 + w * kLg7)));
  const D<W> big_r = t2 + t1;
  const D<W> hfsq = 0.5 * f * f;
  D<W> r = kd * kLn2Hi - ((hfsq - (s * (hfsq + big_r) + kd * kLn2Lo)) - f);
  r = x == 0.0 ? Broadcast<W>(-kInf) : r;
  r = x < 0.0 ? Broadcast<W>(std::numeric_limits<double>::quiet_NaN()) : r;
  r = x < kInf ? r : x + x;  // +inf stays inf, NaN stays NaN
  return r;
}

}  // namespace ftq::simd
