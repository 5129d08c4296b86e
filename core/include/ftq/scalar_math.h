// The scalar counterparts of pack.h's elementwise functions, found by the same unqualified names
// (Abs, Sqrt, SinCos, Select, ...), so that closed_loop.h reads the same for every scalar type.
// Templates over any T that has the std:: overloads: double (the reference path) and ceres::Jet
// (through argument-dependent lookup; tests/core/jet_test.cc instantiates the closed loop with it).
#pragma once

#include <cmath>

namespace ftq {

/// m ? a : b for a scalar condition: double (with conversions), and any other T (ceres::Jet).
inline double Select(bool m, double a, double b) { return m ? a : b; }
template <typename T> inline T Select(bool m, const T& a, const T& b) { return m ? a : b; }
/// Mask from a flag stored as a number (0 = false); also for parameters held as ceres::Jet.
inline bool IsSet(double flag) { return flag != 0.0; }
template <typename T> inline bool IsSet(const T& flag) { return flag != T(0.0); }
/// True when the mask is set (the one lane of a scalar).
inline bool AnyLane(bool m) { return m; }
/// Finite (neither NaN nor ±inf).
inline bool IsFinite(double x) { return std::isfinite(x); }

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

}  // namespace ftq
