// Pack<L>: L doubles processed in lock-step, the lane type of the batched path.
//
// The closed-loop equations (closed_loop.h) are written once, templated on a scalar-like type T.
// With T = double they are the reference path; with T = Pack<kLanes> one evaluation advances kLanes
// instances. Branches are written as Select(mask, a, b) so both instantiations read the same.
// Every operator is a fixed-length loop that the compiler turns into vector instructions; there is
// no allocation and no virtual call.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ftq {

/// Lanes per block of the batched path: 8 doubles = one AVX-512 register, two AVX2 registers.
inline constexpr int kLanes = 8;

template <int L>
struct alignas(64) Pack {
  double v[L];
  static Pack Splat(double x) {
    Pack p;
    for (int i = 0; i < L; ++i) p.v[i] = x;
    return p;
  }
  Pack() = default;
  Pack(double x) {  // NOLINT: implicit broadcast keeps the equations readable
    for (int i = 0; i < L; ++i) v[i] = x;
  }
  double& operator[](int i) { return v[i]; }
  double operator[](int i) const { return v[i]; }
};

/// Lane mask: all bits set (true) or zero (false) per lane, as vector compares produce.
template <int L>
struct alignas(64) Mask {
  std::int64_t v[L];
};

#define FTQ_PACK_BINOP(op)                                                  \
  template <int L>                                                          \
  inline Pack<L> operator op(const Pack<L>& a, const Pack<L>& b) {          \
    Pack<L> r;                                                              \
    for (int i = 0; i < L; ++i) r.v[i] = a.v[i] op b.v[i];                  \
    return r;                                                               \
  }                                                                         \
  template <int L>                                                          \
  inline Pack<L> operator op(const Pack<L>& a, double b) {                  \
    Pack<L> r;                                                              \
    for (int i = 0; i < L; ++i) r.v[i] = a.v[i] op b;                       \
    return r;                                                               \
  }                                                                         \
  template <int L>                                                          \
  inline Pack<L> operator op(double a, const Pack<L>& b) {                  \
    Pack<L> r;                                                              \
    for (int i = 0; i < L; ++i) r.v[i] = a op b.v[i];                       \
    return r;                                                               \
  }                                                                         \
  template <int L>                                                          \
  inline Pack<L>& operator op##=(Pack<L>& a, const Pack<L>& b) {            \
    for (int i = 0; i < L; ++i) a.v[i] = a.v[i] op b.v[i];                  \
    return a;                                                               \
  }
FTQ_PACK_BINOP(+)
FTQ_PACK_BINOP(-)
FTQ_PACK_BINOP(*)
FTQ_PACK_BINOP(/)
#undef FTQ_PACK_BINOP

template <int L>
inline Pack<L> operator-(const Pack<L>& a) {
  Pack<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = -a.v[i];
  return r;
}

#define FTQ_PACK_CMP(op)                                                    \
  template <int L>                                                          \
  inline Mask<L> operator op(const Pack<L>& a, const Pack<L>& b) {          \
    Mask<L> r;                                                              \
    for (int i = 0; i < L; ++i) r.v[i] = a.v[i] op b.v[i] ? -1 : 0;         \
    return r;                                                               \
  }                                                                         \
  template <int L>                                                          \
  inline Mask<L> operator op(const Pack<L>& a, double b) {                  \
    Mask<L> r;                                                              \
    for (int i = 0; i < L; ++i) r.v[i] = a.v[i] op b ? -1 : 0;              \
    return r;                                                               \
  }
FTQ_PACK_CMP(<)
FTQ_PACK_CMP(<=)
FTQ_PACK_CMP(>)
FTQ_PACK_CMP(>=)
#undef FTQ_PACK_CMP

template <int L>
inline Mask<L> operator&&(const Mask<L>& a, const Mask<L>& b) {
  Mask<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = a.v[i] & b.v[i];
  return r;
}
template <int L>
inline Mask<L> operator||(const Mask<L>& a, const Mask<L>& b) {
  Mask<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = a.v[i] | b.v[i];
  return r;
}

// ---- Select and elementwise functions: one overload set for double, one for Pack. ----
inline double Select(bool m, double a, double b) { return m ? a : b; }
template <int L>
inline Pack<L> Select(const Mask<L>& m, const Pack<L>& a, const Pack<L>& b) {
  Pack<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = m.v[i] ? a.v[i] : b.v[i];
  return r;
}

/// Mask from a per-lane flag stored as a number (0 = false), for options that vary per instance.
inline bool IsSet(double flag) { return flag != 0.0; }
template <int L>
inline Mask<L> IsSet(const Pack<L>& flag) {
  Mask<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = flag.v[i] != 0.0 ? -1 : 0;
  return r;
}

#define FTQ_PACK_UNARY(name, expr)                                          \
  template <int L>                                                          \
  inline Pack<L> name(const Pack<L>& a) {                                   \
    Pack<L> r;                                                              \
    for (int i = 0; i < L; ++i) {                                           \
      const double x = a.v[i];                                              \
      r.v[i] = (expr);                                                      \
    }                                                                       \
    return r;                                                               \
  }
FTQ_PACK_UNARY(Abs, std::fabs(x))
FTQ_PACK_UNARY(Sqrt, std::sqrt(x))
FTQ_PACK_UNARY(Sin, std::sin(x))
FTQ_PACK_UNARY(Cos, std::cos(x))
FTQ_PACK_UNARY(Tan, std::tan(x))
FTQ_PACK_UNARY(Atan, std::atan(x))
FTQ_PACK_UNARY(Asin, std::asin(x))
FTQ_PACK_UNARY(Exp, std::exp(x))
FTQ_PACK_UNARY(Log, std::log(x))
FTQ_PACK_UNARY(Ceil, std::ceil(x))
#undef FTQ_PACK_UNARY

template <int L>
inline Pack<L> Min(const Pack<L>& a, const Pack<L>& b) {
  Pack<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return r;
}
template <int L>
inline Pack<L> Max(const Pack<L>& a, const Pack<L>& b) {
  Pack<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
  return r;
}
/// sign(a)·|b| per lane.
template <int L>
inline Pack<L> CopySign(const Pack<L>& mag, const Pack<L>& sgn) {
  Pack<L> r;
  for (int i = 0; i < L; ++i) r.v[i] = std::copysign(mag.v[i], sgn.v[i]);
  return r;
}

// Scalar counterparts, found by the same unqualified names. Kept as templates over any T that has
// the std:: overloads (double; ceres::Jet through ADL), so the reference path stays autodiff-ready.
template <typename T> inline T Abs(const T& x) { using std::abs; return abs(x); }
template <typename T> inline T Sqrt(const T& x) { using std::sqrt; return sqrt(x); }
template <typename T> inline T Sin(const T& x) { using std::sin; return sin(x); }
template <typename T> inline T Cos(const T& x) { using std::cos; return cos(x); }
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
