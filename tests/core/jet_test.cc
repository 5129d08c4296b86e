// closed_loop.h claims to work with ceres::Jet: the reference path (ReferenceMath, scalar T)
// instantiated with Jet gives derivatives of the closed-loop right-hand side, checked here against
// central finite differences of the double instantiation — with respect to the 24 states, and with
// respect to a gain (P = Jet too). Tests may link Ceres; core does not.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "ftq/closed_loop.h"
#include "ftq/random.h"

namespace ftq {
namespace {

using State = std::array<double, kStateSize>;

// A state near hover with errors on both sides of ε = 0.1 and no component at exactly zero
// (sig^a has an infinite slope there for a < 1).
State RandomState(Rng& rng) {
  State x{};
  const double half_width[8] = {0.3, 0.5, 0.3, 1.0, 2.0, 2.0, 0.2, 1.0};
  for (int g = 0; g < 8; ++g) {
    for (int i = 0; i < 3; ++i) {
      double v = rng.Uniform(-half_width[g], half_width[g]);
      if (std::fabs(v) < 0.02) v = std::copysign(0.02, v);
      x[3 * g + i] = v;
    }
  }
  return x;
}

const DesiredT<double> kDesired{{0.1, -0.1, 0.2}, {0.3, 0.05, -0.2}, 0.1};

template <class T, class P>
void Rhs(const KernelParams<P>& k, const T* x, T* dx) {
  DesiredT<T> d;
  for (int i = 0; i < 3; ++i) {
    d.p[i] = T(kDesired.p[i]);
    d.v[i] = T(kDesired.v[i]);
  }
  d.yaw = T(kDesired.yaw);
  ControlOutput<T> out;
  T applied[4];
  EvaluateClosedLoop<ReferenceMath>(k, x, d, static_cast<const Exogenous<T>*>(nullptr), dx, out,
                                    applied);
}

/// Relative step of the finite differences, and the agreement asked. The law has large third
/// derivatives (h^2 f''' of a plain central difference is 2e-5 relative at h = 1e-5 in some states),
/// so the differences are Richardson-extrapolated, (4 D(h/2) - D(h))/3 with truncation O(h^4);
/// rounding (eps |f| / h) stays below 1e-8 of the scale.
constexpr double kStep = 1e-5;
constexpr double kTol = 1e-6;

/// Richardson-extrapolated central difference of the 24 outputs of f(shift, out) at shift 0.
template <class F>
std::array<double, kStateSize> Derivative(F&& f, double h) {
  std::array<double, kStateSize> out{};
  double fp[kStateSize], fm[kStateSize], hp[kStateSize], hm[kStateSize];
  f(h, fp);
  f(-h, fm);
  f(0.5 * h, hp);
  f(-0.5 * h, hm);
  for (int r = 0; r < kStateSize; ++r) {
    const double d1 = (fp[r] - fm[r]) / (2 * h), d2 = (hp[r] - hm[r]) / h;
    out[r] = (4 * d2 - d1) / 3;
  }
  return out;
}

TEST(Jet, StateJacobianOfTheClosedLoopMatchesFiniteDifferences) {
  using J = ceres::Jet<double, kStateSize>;
  Gains g;
  g.mu = 1.3;  // exponents away from 1 so that a wrong power shows in the slope
  g.nu = 0.8;
  const PlantParams plant;
  const KernelParams<double> k = MakeKernelParams(plant, g, ControllerOptions{}, plant);
  Rng rng(11, 0);
  for (int trial = 0; trial < 20; ++trial) {
    const State x = RandomState(rng);
    J xj[kStateSize], dxj[kStateSize];
    for (int i = 0; i < kStateSize; ++i) xj[i] = J(x[i], i);
    Rhs(k, xj, dxj);
    for (int c = 0; c < kStateSize; ++c) {
      const auto shifted = [&](double h, double* f) {
        State xs = x;
        xs[c] += h;
        Rhs(k, xs.data(), f);
      };
      const auto fds = Derivative(shifted, kStep * std::max(1.0, std::fabs(x[c])));
      for (int r = 0; r < kStateSize; ++r) {
        const double fd = fds[r];
        const double ad = dxj[r].v[c];
        const double scale = std::max({1.0, std::fabs(fd), std::fabs(ad)});
        ASSERT_NEAR(ad, fd, kTol * scale) << "d dx[" << r << "] / d x[" << c << "], trial " << trial;
      }
    }
    // and the value part is the double instantiation's, up to the rounding of contracted
    // multiply-adds, which the compiler forms differently for double and Jet expressions
    constexpr double kValueTol = 1e-12;
    double dx[kStateSize];
    Rhs(k, x.data(), dx);
    for (int r = 0; r < kStateSize; ++r) {
      EXPECT_NEAR(dxj[r].a, dx[r], kValueTol * std::max(1.0, std::fabs(dx[r])));
    }
  }
}

TEST(Jet, GainDerivativeOfTheClosedLoopMatchesFiniteDifferences) {
  using J = ceres::Jet<double, 1>;
  const PlantParams plant;
  const KernelParams<double> k = MakeKernelParams(plant, Gains{}, ControllerOptions{}, plant);
  // parameters as Jets: all constant but ρ21 of the roll axis (it enters no precomputed constant)
  KernelParams<J> kj;
  double values[KernelFieldCount()];
  int n = 0;
  ForEachKernelField(k, [&](const double& v) { values[n++] = v; });
  n = 0;
  ForEachKernelField(kj, [&](J& v) { v = J(values[n++]); });
  kj.rho21[0].v[0] = 1.0;
  Rng rng(12, 0);
  for (int trial = 0; trial < 20; ++trial) {
    const State x = RandomState(rng);
    J xj[kStateSize], dxj[kStateSize];
    for (int i = 0; i < kStateSize; ++i) xj[i] = J(x[i]);
    Rhs(kj, xj, dxj);
    const auto shifted = [&](double h, double* f) {
      KernelParams<double> ks = k;
      ks.rho21[0] += h;
      Rhs(ks, x.data(), f);
    };
    const auto fds = Derivative(shifted, kStep * k.rho21[0]);
    bool some_nonzero = false;
    for (int r = 0; r < kStateSize; ++r) {
      const double fd = fds[r];
      const double ad = dxj[r].v[0];
      some_nonzero = some_nonzero || std::fabs(ad) > 1e-3;
      ASSERT_NEAR(ad, fd, kTol * std::max({1.0, std::fabs(fd), std::fabs(ad)})) << "dx[" << r << "]";
    }
    EXPECT_TRUE(some_nonzero) << "ρ21 drives the roll rate";
  }
}

}  // namespace
}  // namespace ftq
