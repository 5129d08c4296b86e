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
// Elementwise transcendental functions of a Pack are the branch-free kernels of simd/exp_log.h and
// simd/trig.h on every register (std::exp / std::sin per lane stay scalar library calls); the
// scalar counterparts (T = double: the reference path; ceres::Jet) are in scalar_math.h and keep
// calling std::.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "ftq/scalar_math.h"
#include "ftq/simd/exp_log.h"
#include "ftq/simd/trig.h"
#include "ftq/simd/vector.h"

namespace ftq {

/// Lanes per block of the batched path: two AVX-512 registers (see the layout note above).
inline constexpr int kLanes = 16;

template <int L>
struct Pack {
  static constexpr int kW = L < simd::kNativeLanes ? L : simd::kNativeLanes;  ///< lanes per chunk
  static constexpr int kN = L / kW;                                           ///< chunks
  static_assert(L % kW == 0, "lane count must be a multiple of the native width");
  using V = typename simd::VecTypes<kW>::D;
  V c[kN];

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

// ---- Select and flags of a Pack (the scalar overloads: scalar_math.h) ----
template <int L>
inline Pack<L> Select(const Mask<L>& m, const Pack<L>& a, const Pack<L>& b) {
  Pack<L> r;
  for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = m.c[k] ? a.c[k] : b.c[k];
  return r;
}

/// Mask from a per-lane flag stored as a number (0 = false), for options that vary per instance.
template <int L>
inline Mask<L> IsSet(const Pack<L>& flag) {
  return flag != 0.0;
}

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
#define FTQ_PACK_BINARY(name, kernel)                                                        \
  template <int L>                                                                           \
  inline Pack<L> name(const Pack<L>& a, const Pack<L>& b) {                                  \
    Pack<L> r;                                                                               \
    for (int k = 0; k < Pack<L>::kN; ++k) r.c[k] = simd::kernel<Pack<L>::kW>(a.c[k], b.c[k]); \
    return r;                                                                                \
  }
FTQ_PACK_BINARY(Min, MinV)
FTQ_PACK_BINARY(Max, MaxV)
FTQ_PACK_BINARY(CopySign, CopySignV)  // |a| with the sign of b, per lane
#undef FTQ_PACK_BINARY
/// Finite per lane (neither NaN nor ±inf).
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
