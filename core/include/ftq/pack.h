// Pack<L>: L doubles processed in lock-step, the lane type of the batched path.
//
// The closed-loop equations (closed_loop.h) are written once, templated on a scalar-like type T.
// With T = double they are the reference path; with T = Pack<kLanes> one evaluation advances kLanes
// instances. Branches are written as Select(mask, a, b) so both instantiations read the same.
//
// Layout. A Pack is an array of native vector registers (GCC/Clang vector extensions,
// `double __attribute__((vector_size(...)))`): 8 doubles per chunk with AVX-512, 4 with AVX, 2 with
// SSE2. Every operator is one vector instruction per chunk by construction, not a lane loop left to
// the auto-vectoriser (which gives up once the loops are inlined into a function as large as the
// controller). kLanes = 16 is two AVX-512 chunks: each operator issues two independent
// instructions, which hides the latency of the long dependent chains of the control law
// (sig → α → ξ2 → sig → U) that one register alone leaves the core waiting on. Lanes are read and
// written as p[i]. No allocation, no virtual call.
//
// Elementwise transcendental functions of a Pack are this file's own branch-free kernels
// (namespace simd), because std::exp / std::sin per lane stay scalar library calls:
//   Exp      Cody–Waite x = n ln2 + r, |r| ≤ ln2/2 (fdlibm's split of ln 2), degree-11 polynomial
//            (Chebyshev fit, 1.6e-17 relative), 2^n in the exponent bits as two factors so that
//            subnormal results and overflow come out as exp's;  ExpFinite: the same without the
//            special cases, for arguments whose result is a normal number;
//   Log      fdlibm's e_log.c: x = 2^k m, m in [√½, √2), s = (m − 1)/(m + 1), minimax in s²;
//   SinCos   one reduction by the nearest multiple of π/2 (π/2 in four 33-bit parts, every product
//            exact for |x| < kTrigMaxArg), fdlibm's k_sin.c / k_cos.c on |r| ≤ π/4, the quadrant
//            by selects and sign flips; lanes beyond kTrigMaxArg (or non-finite) take std::sin /
//            std::cos on a cold path;
//   Atan     fdlibm's s_atan.c: five intervals (7/16, 11/16, 19/16, 39/16) as selects, one division;
//            Asin(x) = Atan(x / sqrt((1 − x)(1 + x)));
//   SigPowPair  sign(x)|x|^a and sign(x)|x|^b from one log2 (16-entry table of 1/c and log2 c,
//            |r| ≤ 0.031, degree-9 polynomial) and two exp2 (degree-11 polynomial on |f| ≤ 1/2);
//            log2|x| and y = a·log2|x| are carried as double-doubles (Fast2Sum, FMA product
//            error), so the result does not lose the |y|·2^-53 that exp(a·log|x|) loses.
// Accuracy against glibc (tests/core/fast_math_test.cc measures it):
//   Exp, ExpFinite, Log, Sin, Cos, Atan ≤ 1 ulp; Asin ≤ 2 ulp; Sin/Cos ≤ 2 ulp for |x| up to 1e5;
//   SigPowPair ≤ 1 ulp against pow (with FMA; without it ≤ (2 + 0.7·|a·log2|x||) ulp);
//   it saturates near the ends of the normal range: |x|^a below 2^-1021 returns about 2^-1021
//   (or 0 for |x| < 2^-1022), above 2^1022 about 2^1022 instead of inf; ±inf and NaN pass;
//   exponents a, b < 21.
// The scalar overloads (T = double: the reference path; ceres::Jet) keep calling std::.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif

namespace ftq {

namespace simd {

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

}  // namespace simd

/// Lanes per block of the batched path: two AVX-512 registers (see the layout note above).
inline constexpr int kLanes = 16;

template <int L>
struct Pack {
  static constexpr int kW = L < simd::kNativeLanes ? L : simd::kNativeLanes;  ///< lanes per chunk
  static constexpr int kN = L / kW;                                           ///< chunks
  static_assert(L % kW == 0, "lane count must be a multiple of the native width");
  using V = typename simd::VecTypes<kW>::D;
  V c[kN];

  static Pack Splat(double x) { return Pack(x); }
  Pack() = default;
  Pack(double x) {  // NOLINT: implicit broadcast keeps the equations readable
    for (int k = 0; k < kN; ++k) {
      for (int i = 0; i < kW; ++i) c[k][i] = x;
    }
  }
  double& operator[](int i) { return c[i / kW][i % kW]; }
  double operator[](int i) const { return c[i / kW][i % kW]; }
};

/// Lane mask: all bits set (true) or zero (false) per lane, as vector compares produce.
template <int L>
struct Mask {
  static constexpr int kW = Pack<L>::kW, kN = Pack<L>::kN;
  using V = typename simd::VecTypes<kW>::I;
  V c[kN];
  bool operator[](int i) const { return c[i / kW][i % kW] != 0; }
};

// Elementwise operators: one vector instruction per register. `R` is Pack for arithmetic and
// Mask for comparisons.
#define FTQ_PACK_OP(op, R)                                                                   \
  template <int L>                                                                           \
  inline R<L> operator op(const Pack<L>& a, const Pack<L>& b) {                              \
    R<L> r;                                                                                  \
    for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = a.c[k] op b.c[k];                         \
    return r;                                                                                \
  }                                                                                          \
  template <int L>                                                                           \
  inline R<L> operator op(const Pack<L>& a, double b) {                                      \
    R<L> r;                                                                                  \
    for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = a.c[k] op b;                              \
    return r;                                                                                \
  }                                                                                          \
  template <int L>                                                                           \
  inline R<L> operator op(double a, const Pack<L>& b) {                                      \
    R<L> r;                                                                                  \
    for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = a op b.c[k];                              \
    return r;                                                                                \
  }
#define FTQ_PACK_ARITHMETIC(op)                                                              \
  FTQ_PACK_OP(op, Pack)                                                                      \
  template <int L>                                                                           \
  inline Pack<L>& operator op##=(Pack<L>& a, const Pack<L>& b) {                             \
    for (int k = 0; k < Pack<L>::kN; ++k) a.c[k] = a.c[k] op b.c[k];                         \
    return a;                                                                                \
  }
FTQ_PACK_ARITHMETIC(+)
FTQ_PACK_ARITHMETIC(-)
FTQ_PACK_ARITHMETIC(*)
FTQ_PACK_ARITHMETIC(/)
FTQ_PACK_OP(<, Mask)
FTQ_PACK_OP(<=, Mask)
FTQ_PACK_OP(>, Mask)
FTQ_PACK_OP(>=, Mask)
FTQ_PACK_OP(==, Mask)
FTQ_PACK_OP(!=, Mask)
#undef FTQ_PACK_ARITHMETIC
#undef FTQ_PACK_OP

template <int L>
inline Pack<L> operator-(const Pack<L>& a) {
  Pack<L> r;
  for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = -a.c[k];
  return r;
}

#define FTQ_MASK_BINOP(op, bitop)                                                            \
  template <int L>                                                                           \
  inline Mask<L> operator op(const Mask<L>& a, const Mask<L>& b) {                           \
    Mask<L> r;                                                                               \
    for (int k = 0; k < Mask<L>::kN; ++k) r.c[k] = a.c[k] bitop b.c[k];                      \
    return r;                                                                                \
  }
FTQ_MASK_BINOP(&&, &)
FTQ_MASK_BINOP(||, |)
#undef FTQ_MASK_BINOP
template <int L>
inline Mask<L> operator!(const Mask<L>& a) {
  Mask<L> r;
  for (int k = 0; k < Mask<L>::kN; ++k) r.c[k] = ~a.c[k];
  return r;
}

/// True when some lane of the mask is set (one test-and-branch for a 16-lane mask with AVX-512).
inline bool AnyLane(bool m) { return m; }
template <int L>
inline bool AnyLane(const Mask<L>& m) {
  typename Mask<L>::V any = m.c[0];
  for (int k = 1; k < Mask<L>::kN; ++k) any |= m.c[k];
#if defined(__AVX512F__)
  if constexpr (Mask<L>::kW == 8) return _mm512_test_epi64_mask((__m512i)any, (__m512i)any) != 0;
#endif
#if defined(__AVX__)
  if constexpr (Mask<L>::kW == 4) return !_mm256_testz_si256((__m256i)any, (__m256i)any);
#endif
  std::int64_t bits = 0;
  for (int i = 0; i < Mask<L>::kW; ++i) bits |= any[i];
  return bits != 0;
}

// ---- Select and elementwise functions: one overload set for double, one for Pack. ----
inline double Select(bool m, double a, double b) { return m ? a : b; }
template <int L>
inline Pack<L> Select(const Mask<L>& m, const Pack<L>& a, const Pack<L>& b) {
  Pack<L> r;
  for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = m.c[k] ? a.c[k] : b.c[k];
  return r;
}

/// Mask from a per-lane flag stored as a number (0 = false), for options that vary per instance.
inline bool IsSet(double flag) { return flag != 0.0; }
template <int L>
inline Mask<L> IsSet(const Pack<L>& flag) {
  return flag != 0.0;
}

// ---- branch-free vector kernels on one native register of W lanes --------------------------------
namespace simd {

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
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // fdlibm: n·kLn2Hi exact for |n| < 2^11
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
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

/// |x| up to which SinCos reduces in the vector kernel: q = round(2x/π) < 2^20, so every product
/// q·(part of π/2) below is exact.
inline constexpr double kTrigMaxArg = 1e6;

/// sin(x) and cos(x) for |x| ≤ kTrigMaxArg; ≤ 1 ulp for |x| ≤ π, ≤ 2 ulp up to 1e5.
template <int W>
inline void SinCos(D<W> x, D<W>& sin_x, D<W>& cos_x) {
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
  const D<W> t = x * k2OverPi + kRoundShifter;
  const D<W> q = t - kRoundShifter;  // nearest multiple of π/2
  const U<W> qi = Bits<W>(t) - static_cast<std::uint64_t>(kRoundShifterBits);
  // r = x − q π/2: the first difference is exact (Sterbenz), the later terms are tiny
  D<W> r = x - q * kPio2A;
  r = r - q * kPio2B;
  r = r - q * kPio2C;
  r = r - q * kPio2D;  // |r| ≤ π/4 (+ rounding)
  const D<W> z = r * r, w = z * z;
  const D<W> sr = kS2 + z * (kS3 + z * kS4) + z * w * (kS5 + z * kS6);
  const D<W> sin_r = r + z * r * (kS1 + z * sr);
  const D<W> cr = z * (kC1 + z * (kC2 + z * kC3)) + w * w * (kC4 + z * (kC5 + z * kC6));
  const D<W> hz = 0.5 * z, one_minus_hz = 1.0 - hz;
  const D<W> cos_r = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * cr);
  // quadrant q mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s)
  const I<W> swap = (I<W>)(qi & 1) != 0;
  const D<W> sv = swap ? cos_r : sin_r;
  const D<W> cv = swap ? sin_r : cos_r;
  sin_x = FromBits<W>(Bits<W>(sv) ^ ((qi & 2) << 62));
  cos_x = FromBits<W>(Bits<W>(cv) ^ (((qi + 1) & 2) << 62));
}

/// atan(x); ≤ 1 ulp. atan(±inf) = ±π/2, NaN → NaN.
template <int W>
inline D<W> Atan(D<W> x) {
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
  const D<W> a = AbsV<W>(x);
  const I<W> i0 = a >= 0.4375, i1 = a >= 0.6875, i2 = a >= 1.1875, i3 = a >= 2.4375;
  // reduced argument num/den and atan(c) = hi + lo, chosen by selects
  D<W> num = a, den = Broadcast<W>(1.0), hi = D<W>{}, lo = D<W>{};
  num = i0 ? 2.0 * a - 1.0 : num;
  den = i0 ? 2.0 + a : den;
  hi = i0 ? Broadcast<W>(kHi[0]) : hi;
  lo = i0 ? Broadcast<W>(kLo[0]) : lo;
  num = i1 ? a - 1.0 : num;
  den = i1 ? a + 1.0 : den;
  hi = i1 ? Broadcast<W>(kHi[1]) : hi;
  lo = i1 ? Broadcast<W>(kLo[1]) : lo;
  num = i2 ? a - 1.5 : num;
  den = i2 ? 1.0 + 1.5 * a : den;
  hi = i2 ? Broadcast<W>(kHi[2]) : hi;
  lo = i2 ? Broadcast<W>(kLo[2]) : lo;
  num = i3 ? Broadcast<W>(-1.0) : num;
  den = i3 ? a : den;
  hi = i3 ? Broadcast<W>(kHi[3]) : hi;
  lo = i3 ? Broadcast<W>(kLo[3]) : lo;
  const D<W> y = num / den;
  const D<W> z = y * y, w = z * z;
  const D<W> s1 = z * (kAt0 + w * (kAt2 + w * (kAt4 + w * (kAt6 + w * (kAt8 + w * kAt10)))));
  const D<W> s2 = w * (kAt1 + w * (kAt3 + w * (kAt5 + w * (kAt7 + w * kAt9))));
  const D<W> res = hi - ((y * (s1 + s2) - lo) - y);
  return CopySignV<W>(res, x);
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

}  // namespace simd

// ---- elementwise functions of a Pack: the kernel above on every chunk ---------------------------

#define FTQ_PACK_UNARY(name, kernel)                                                         \
  template <int L>                                                                           \
  inline Pack<L> name(const Pack<L>& a) {                                                    \
    Pack<L> r;                                                                               \
    for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = simd::kernel<Pack<L>::kW>(a.c[k]);        \
    return r;                                                                                \
  }
FTQ_PACK_UNARY(Abs, AbsV)
FTQ_PACK_UNARY(Sqrt, SqrtV)
FTQ_PACK_UNARY(Ceil, CeilV)
FTQ_PACK_UNARY(Exp, Exp)
FTQ_PACK_UNARY(ExpFinite, ExpFinite)
FTQ_PACK_UNARY(Log, Log)
FTQ_PACK_UNARY(Atan, Atan)
#undef FTQ_PACK_UNARY

/// asin(x) = atan(x / sqrt((1 − x)(1 + x))); asin(±1) = ±π/2 through atan(±inf).
template <int L>
inline Pack<L> Asin(const Pack<L>& a) {
  Pack<L> r;
  for (int k = 0; k < Pack<L>::kN; ++k) {
    r.c[k] = simd::Atan<Pack<L>::kW>(a.c[k] / simd::SqrtV<Pack<L>::kW>((1.0 - a.c[k]) * (1.0 + a.c[k])));
  }
  return r;
}
template <int L>
inline Pack<L> Tan(const Pack<L>& a) {  // not on the hot path
  Pack<L> r;
  for (int i = 0; i < L; ++i) r[i] = std::tan(a[i]);
  return r;
}
template <int L>
inline Pack<L> Min(const Pack<L>& a, const Pack<L>& b) {
  Pack<L> r;
  for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = simd::MinV<Pack<L>::kW>(a.c[k], b.c[k]);
  return r;
}
template <int L>
inline Pack<L> Max(const Pack<L>& a, const Pack<L>& b) {
  Pack<L> r;
  for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = simd::MaxV<Pack<L>::kW>(a.c[k], b.c[k]);
  return r;
}
/// sign(sgn)·|mag| per lane.
template <int L>
inline Pack<L> CopySign(const Pack<L>& mag, const Pack<L>& sgn) {
  Pack<L> r;
  for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = simd::CopySignV<Pack<L>::kW>(mag.c[k], sgn.c[k]);
  return r;
}
/// Finite per lane (neither NaN nor ±inf).
inline bool IsFinite(double x) { return std::isfinite(x); }
template <int L>
inline Mask<L> IsFinite(const Pack<L>& x) {
  return Abs(x) <= std::numeric_limits<double>::max();  // false for ±inf and NaN
}

/// sin and cos of every lane from one range reduction.
template <int L>
inline void SinCos(const Pack<L>& a, Pack<L>& s, Pack<L>& c) {
  for (int k = 0; k < Pack<L>::kN; ++k) simd::SinCos<Pack<L>::kW>(a.c[k], s.c[k], c.c[k]);
  // huge or non-finite angles: the library's answer (NaN for ±inf and NaN)
  if (AnyLane(!(Abs(a) <= simd::kTrigMaxArg))) [[unlikely]] {
    for (int i = 0; i < L; ++i) {
      if (!(std::fabs(a[i]) <= simd::kTrigMaxArg)) {
        s[i] = std::sin(a[i]);
        c[i] = std::cos(a[i]);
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

/// sig^a(x) = sign(x)|x|^a and sig^b(x) of the same x, sharing one logarithm (FastMath).
template <int L>
inline void SigPowPair(const Pack<L>& x, const Pack<L>& a, const Pack<L>& b, Pack<L>& sig_a,
                       Pack<L>& sig_b) {
  for (int k = 0; k < Pack<L>::kN; ++k) {
    simd::SigPowPair<Pack<L>::kW>(x.c[k], a.c[k], b.c[k], sig_a.c[k], sig_b.c[k]);
  }
}
/// Scalar counterpart: exp(a log|x|) with the library's functions; |x| = 0 gives log = −inf and
/// exp(−inf) = 0, so sig(0) = 0 without a branch.
inline void SigPowPair(double x, double a, double b, double& sig_a, double& sig_b) {
  const double l = std::log(std::fabs(x));
  sig_a = std::copysign(std::exp(a * l), x);
  sig_b = std::copysign(std::exp(b * l), x);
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
template <typename T> inline T ExpFinite(const T& x) { using std::exp; return exp(x); }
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
template <int L> inline double& LaneRef(Pack<L>& x, int l) { return x[l]; }
template <int L> inline double LaneOf(const Pack<L>& x, int l) { return x[l]; }
inline bool LaneOf(bool m, int) { return m; }
template <int L> inline bool LaneOf(const Mask<L>& m, int l) { return m[l]; }

}  // namespace ftq
