// Trigonometric kernels on one native register (see simd/vector.h):
//   SinCos   one reduction by the nearest multiple of π/2 (π/2 in four 33-bit parts, every product
//            exact for |x| < kTrigMaxArg), fdlibm's k_sin.c / k_cos.c on |r| ≤ π/4, the quadrant
//            by selects and sign flips; lanes beyond kTrigMaxArg (or non-finite) are left to the
//            caller (Pack's SinCos takes std::sin / std::cos on a cold path);
//   Atan     fdlibm's s_atan.c: five intervals (7/16, 11/16, 19/16, 39/16) as selects, one division;
//            Asin(x) = Atan(x / sqrt((1 − x)(1 + x))) (pack.h).
// Accuracy against glibc (tests/core/fast_math_test.cc): Sin, Cos, Atan ≤ 1 ulp; Asin ≤ 2 ulp;
// Sin/Cos ≤ 2 ulp for |x| up to 1e5.
#pragma once

#include <cstdint>

#include "ftq/simd/vector.h"

namespace ftq::simd {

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

}  // namespace ftq::simd
