// The batched path's vector kernels (pack.h, simd/) against the C library, and the batched path against
// the reference path on whole flights: the bounds docs/performance.md documents.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "ftq/random.h"
#include "test_util.h"

namespace ftq {
namespace {

using LanePack = Pack<kLanes>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Distance from `got` to `want` in units of the last place of `want` (glibc's own results are
/// within 1 ulp of the true value, so a kernel within 1 ulp of the truth may be 2 from glibc).
double UlpError(double got, double want) {
  if (std::isnan(want)) return std::isnan(got) ? 0.0 : kInf;
  if (got == want) return 0.0;
  if (std::isinf(want) || std::isinf(got)) return kInf;
  const double a = std::fabs(want);
  const double ulp = a < std::numeric_limits<double>::min() ? std::numeric_limits<double>::denorm_min()
                                                            : std::nextafter(a, kInf) - a;
  return std::fabs(got - want) / ulp;
}

/// Largest UlpError of f (on packs) against g (per value) over `samples` values of `draw`.
double WorstUlp(const std::function<LanePack(const LanePack&)>& f, double (*g)(double),
                const std::function<double(Rng&)>& draw, int samples = 20000) {
  Rng rng(5, 0);
  double worst = 0;
  for (int s = 0; s < samples; s += kLanes) {
    LanePack x;
    for (int l = 0; l < kLanes; ++l) x[l] = draw(rng);
    const LanePack y = f(x);
    for (int l = 0; l < kLanes; ++l) worst = std::max(worst, UlpError(y[l], g(x[l])));
  }
  return worst;
}
std::function<double(Rng&)> Uniform(double lo, double hi) {
  return [=](Rng& r) { return r.Uniform(lo, hi); };
}
/// |x| log-uniform over [10^lo, 10^hi] with a random sign when `signed_values`.
std::function<double(Rng&)> LogUniform(double lo, double hi, bool signed_values) {
  return [=](Rng& r) {
    const double m = std::pow(10.0, r.Uniform(lo, hi));
    return signed_values && r.Uniform() < 0.5 ? -m : m;
  };
}

// Bounds measured against glibc and documented in simd/exp_log.h, simd/trig.h and docs/performance.md.
constexpr double kExpMaxUlp = 1.0;     // Exp, ExpFinite
constexpr double kLogMaxUlp = 1.0;
constexpr double kTrigMaxUlp = 1.0;    // Sin, Cos for |x| ≤ π; Atan everywhere
constexpr double kTrigFarMaxUlp = 2.0;  // Sin, Cos up to |x| = 1e5 (rounding of the reduction)
constexpr double kAsinMaxUlp = 2.0;    // atan of a quotient and a square root
constexpr double kSigMaxUlp = 2.0;     // SigPowPair against pow: 1 measured (exp2 rounding + pow's own)
#if defined(__FMA__)
constexpr double kSigUlpPerExponent = 0.0;  // the exponent's product error is exact by FMA
#else
constexpr double kSigUlpPerExponent = 0.75;  // without FMA: + ln2·|a·log2|x|| ulp (simd/exp_log.h)
#endif

TEST(FastMathKernels, ExpAndLogWithinOneUlpOfTheLibrary) {
  auto exp = [](const LanePack& x) { return Exp(x); };
  auto exp_finite = [](const LanePack& x) { return ExpFinite(x); };
  auto log = [](const LanePack& x) { return Log(x); };
  // the ranges of the RBF axis sums (−u², 2u with |u| ≤ 26.6) and of general use
  EXPECT_LE(WorstUlp(exp, std::exp, Uniform(-745.0, 709.7)), kExpMaxUlp);
  EXPECT_LE(WorstUlp(exp, std::exp, Uniform(-2.0, 2.0)), kExpMaxUlp);
  EXPECT_LE(WorstUlp(exp_finite, std::exp, Uniform(-708.0, 708.0)), kExpMaxUlp);
  EXPECT_LE(WorstUlp(exp_finite, std::exp, Uniform(-60.0, 60.0)), kExpMaxUlp);
  EXPECT_LE(WorstUlp(log, std::log, LogUniform(-320.0, 308.0, false)), kLogMaxUlp);
  EXPECT_LE(WorstUlp(log, std::log, Uniform(0.5, 2.0)), kLogMaxUlp);
}

TEST(FastMathKernels, ExpAndLogSpecialValuesAreTheLibrarys) {
  // zeros, infinities, NaN, subnormal arguments and results, the overflow threshold
  const double xs[] = {0.0, -0.0, kInf, -kInf, kNaN, 1e-310, 5e-324, 709.78, 709.79, -745.1, -745.2};
  for (double x : xs) {
    EXPECT_EQ(UlpError(Exp(LanePack(x))[3], std::exp(x)), 0.0) << "exp " << x;
    if (x >= 0.0 || std::isnan(x)) {
      EXPECT_EQ(UlpError(Log(LanePack(x))[5], std::log(x)), 0.0) << "log " << x;
    }
  }
  EXPECT_TRUE(std::isnan(Log(LanePack(-1.0))[0]));
}

TEST(FastMathKernels, TrigonometryWithinTheDocumentedUlp) {
  auto sin = [](const LanePack& x) { return Sin(x); };
  auto cos = [](const LanePack& x) { return Cos(x); };
  auto atan = [](const LanePack& x) { return Atan(x); };
  auto asin = [](const LanePack& x) { return Asin(x); };
  EXPECT_LE(WorstUlp(sin, std::sin, Uniform(-M_PI, M_PI)), kTrigMaxUlp);
  EXPECT_LE(WorstUlp(cos, std::cos, Uniform(-M_PI, M_PI)), kTrigMaxUlp);
  EXPECT_LE(WorstUlp(sin, std::sin, Uniform(-1e5, 1e5)), kTrigFarMaxUlp);
  EXPECT_LE(WorstUlp(cos, std::cos, Uniform(-1e5, 1e5)), kTrigFarMaxUlp);
  EXPECT_LE(WorstUlp(atan, std::atan, Uniform(-5.0, 5.0)), kTrigMaxUlp);
  EXPECT_LE(WorstUlp(atan, std::atan, LogUniform(-300.0, 300.0, true)), kTrigMaxUlp);
  EXPECT_LE(WorstUlp(asin, std::asin, Uniform(-1.0, 1.0)), kAsinMaxUlp);
  EXPECT_LE(WorstUlp(asin, std::asin, Uniform(-1e-3, 1e-3)), kAsinMaxUlp);
  // beyond the vector reduction, and at the special values: the library's answers
  const double xs[] = {2e6, -3e9, 1e300, kInf, -kInf, kNaN, 0.0};
  for (double x : xs) {
    LanePack s, c;
    SinCos(LanePack(x), s, c);
    EXPECT_EQ(UlpError(s[7], std::sin(x)), 0.0) << x;
    EXPECT_EQ(UlpError(c[7], std::cos(x)), 0.0) << x;
  }
  EXPECT_EQ(Asin(LanePack(1.0))[0], std::asin(1.0));
  EXPECT_EQ(Asin(LanePack(-1.0))[0], std::asin(-1.0));
  EXPECT_EQ(Atan(LanePack(kInf))[0], std::atan(kInf));
}

TEST(FastMathKernels, SigPowPairWithinTwoUlpOfPow) {
  Rng rng(9, 0);
  double worst = 0;
  for (int s = 0; s < 20000; s += kLanes) {
    LanePack x, a, b, sa, sb;
    for (int l = 0; l < kLanes; ++l) {
      // |x|^a stays a normal number (saturation is checked below): |x| in [1e-150, 1e150]
      x[l] = (l % 2 ? -1.0 : 1.0) * std::pow(10.0, rng.Uniform(-150.0, 150.0) * (s % 3 == 0 ? 1.0 : 0.01));
      a[l] = rng.Uniform(1.0, 2.0);  // 2μ − 1 for μ in [1, 1.5]
      b[l] = rng.Uniform(0.4, 1.0);  // 2ν − 1 for ν in [0.7, 1]
    }
    SigPowPair(x, a, b, sa, sb);
    for (int l = 0; l < kLanes; ++l) {
      const double m = std::fabs(x[l]), y = std::fabs(a[l] * std::log2(m));
      // error in units of the bound, so that `worst` ≤ kSigMaxUlp holds with or without FMA
      const double scale = kSigMaxUlp / (kSigMaxUlp + kSigUlpPerExponent * y);
      worst = std::max(worst, scale * UlpError(sa[l], std::copysign(std::pow(m, a[l]), x[l])));
      worst = std::max(worst, scale * UlpError(sb[l], std::copysign(std::pow(m, b[l]), x[l])));
    }
  }
  EXPECT_LE(worst, kSigMaxUlp);
  std::printf("SigPowPair: %.2f ulp from pow at worst\n", worst);
  // special values: sig(±0) = ±0, subnormal → 0, ±inf and NaN pass, huge saturates finite
  LanePack sa, sb;
  const double xs[] = {0.0, -0.0, 1e-310, kInf, -kInf, kNaN, 1e306, -1e-305};
  LanePack x(0.0);
  for (int l = 0; l < 8; ++l) x[l] = xs[l];
  SigPowPair(x, LanePack(1.5), LanePack(0.9), sa, sb);
  EXPECT_EQ(sa[0], 0.0);
  EXPECT_TRUE(std::signbit(sa[1]) && sa[1] == 0.0);
  EXPECT_EQ(sa[2], 0.0);
  EXPECT_EQ(sa[3], kInf);
  EXPECT_EQ(sb[4], -kInf);
  EXPECT_TRUE(std::isnan(sa[5]) && std::isnan(sb[5]));
  EXPECT_TRUE(std::isfinite(sa[6]) && sa[6] > 1e307);         // (1e306)^1.5 saturates below inf
  EXPECT_TRUE(sa[7] < 0.0 && sa[7] >= -0x1p-1020);            // (1e-305)^1.5 saturates at 2^-1021
}

using test::WorstMetricDiff;

Instance PerturbedInstance(std::uint64_t seed, int trajectory) {
  Rng rng(21, seed);
  Instance in;
  in.trajectory = trajectory;
  for (int a = 0; a < 3; ++a) {
    in.initial.position[a] = rng.Uniform(-0.5, 0.5);
    in.initial.attitude[a] = rng.Uniform(-0.1, 0.1);
  }
  return in;
}

/// The documented bound of the batched path against the reference path (docs/performance.md):
/// every metric within 1e-9 relative while the flight is well conditioned (measured ≤ 1e-11).
constexpr double kBatchMetricsRel = 1e-9;

TEST(BatchedAgainstReference, PaperFlightUpToTheCornerWithin1e9) {
  BatchProblem pb;
  pb.simulation.t_end = 19.0;  // the first velocity jump of the trajectory is at 20 s
  pb.instances = {PerturbedInstance(0, 0), PerturbedInstance(1, 0), PerturbedInstance(2, 0)};
  pb.instances[2].controller.switching = Switching::kNorm;
  const BatchResult batch = SimulateBatch(pb);
  double worst = 0;
  for (size_t i = 0; i < pb.instances.size(); ++i) {
    const InstanceResult ref = SimulateReference(pb.instances[i], pb.trajectories[0], pb.simulation);
    const InstanceResult& b = batch.instances[i];
    ASSERT_EQ(ref.status, b.status) << i;
    const double d = WorstMetricDiff(ref.metrics, b.metrics);
    worst = std::max(worst, d);
    EXPECT_LE(d, kBatchMetricsRel) << "instance " << i;
    EXPECT_EQ(ref.metrics.position_settled, b.metrics.position_settled) << i;
    EXPECT_EQ(ref.metrics.attitude_settled, b.metrics.attitude_settled) << i;
    EXPECT_EQ(ref.metrics.settling_time_position, b.metrics.settling_time_position) << i;
    EXPECT_EQ(ref.metrics.settling_time_attitude, b.metrics.settling_time_attitude) << i;
  }
  std::printf("paper flight to 19 s: largest batched/reference metric difference %.2e\n", worst);
}

/// Over long flights the closed loop amplifies rounding: the fractional powers sig^(2ν−1) are not
/// Lipschitz at zero error, and the paper trajectory jumps at 20, 30 and 45 s, so one ulp in one
/// initial coordinate moves the 50-s metrics of the reference path itself by up to ~1e-6 (helix
/// and figure eight: ~1e-3). No kernel that is not bit-identical to the reference can promise 1e-9
/// there. The bound: the batched path differs from the reference by at most kBatchMetricsRel or
/// kConditioningFactor times the reference's own response to one-ulp changes of the initial
/// position, whichever is larger (measured factor: ≤ 2).
constexpr double kConditioningFactor = 10.0;

TEST(BatchedAgainstReference, FiftySecondFlightsWithinTheOneUlpSensitivityOfTheReference) {
  BatchProblem pb;
  pb.simulation.t_end = 50.0;
  TrajectorySpec hover, helix, eight;
  hover.type = TrajectoryType::kSetpoint;
  hover.position = {0.5, -0.5, 1.0};
  helix.type = TrajectoryType::kHelix;
  helix.radius = 1.5;
  eight.type = TrajectoryType::kFigureEight;
  pb.trajectories = {TrajectorySpec{}, hover, helix, eight};
  for (int c = 0; c < 5; ++c) pb.instances.push_back(PerturbedInstance(10 + c, c % 4));
  pb.instances[4].controller.switching = Switching::kNorm;
  const BatchResult batch = SimulateBatch(pb);
  for (size_t c = 0; c < pb.instances.size(); ++c) {
    const Instance& in = pb.instances[c];
    const TrajectorySpec& traj = pb.trajectories[in.trajectory];
    const InstanceResult ref = SimulateReference(in, traj, pb.simulation);
    double sensitivity = 0;
    for (int a = 0; a < 3; ++a) {
      Instance moved = in;
      moved.initial.position[a] = std::nextafter(in.initial.position[a], 1.0);
      sensitivity = std::max(
          sensitivity, WorstMetricDiff(ref.metrics, SimulateReference(moved, traj, pb.simulation).metrics));
    }
    const InstanceResult& b = batch.instances[c];
    ASSERT_EQ(ref.status, b.status) << c;
    const double d = WorstMetricDiff(ref.metrics, b.metrics);
    EXPECT_LE(d, std::max(kBatchMetricsRel, kConditioningFactor * sensitivity)) << "case " << c;
    std::printf("50 s, trajectory %d%s: batched/reference %.2e, reference under 1-ulp x0 changes %.2e\n",
                in.trajectory, c == 4 ? " (norm switching)" : "", d, sensitivity);
  }
}

TEST(BatchedAgainstReference, DivergenceIsReportedAtTheSameStepWithTheSameCause) {
  // the literal paper configuration (no safeguard) diverges near the 20-s corner (SPEC §4)
  BatchProblem pb;
  pb.simulation.t_end = 25.0;
  for (int i = 0; i < 3; ++i) {
    Instance in;
    in.controller.safeguard = false;
    in.initial.position = {0.01 * i, 0.0, 0.0};
    pb.instances.push_back(in);
  }
  const BatchResult batch = SimulateBatch(pb);
  for (int i = 0; i < 3; ++i) {
    const InstanceResult ref = SimulateReference(pb.instances[i], pb.trajectories[0], pb.simulation);
    const InstanceResult& b = batch.instances[i];
    ASSERT_TRUE(ref.diverged()) << i;
    ASSERT_TRUE(b.diverged()) << i;
    EXPECT_EQ(ref.cause, b.cause) << i;
    EXPECT_NEAR(ref.diverged_at, b.diverged_at, pb.simulation.dt + 1e-12) << i;
    EXPECT_LE(WorstMetricDiff(ref.metrics, b.metrics), kBatchMetricsRel) << "instance " << i;
  }
}

TEST(BatchedPath, BlockWidthChangesNoResultBit) {
  // 40 instances: one thread flies blocks of kLanes, two threads blocks of one register (see
  // UseWideBlocks in simulate.cc); both must give the same bits.
  BatchProblem pb;
  pb.simulation.t_end = 1.0;
  pb.record = {0, 39};
  for (int i = 0; i < 40; ++i) {
    Rng rng(3, static_cast<std::uint64_t>(i));
    Instance in;
    for (int a = 0; a < 3; ++a) in.initial.position[a] = rng.Uniform(-0.5, 0.5);
    in.gains.mu = rng.Uniform(1.005, 1.3);
    pb.instances.push_back(in);
  }
  const BatchResult wide = SimulateBatch(pb, {.threads = 1});
  const BatchResult narrow = SimulateBatch(pb, {.threads = 2});
  for (size_t i = 0; i < pb.instances.size(); ++i) {
    EXPECT_EQ(wide.instances[i].final_state, narrow.instances[i].final_state) << i;
    EXPECT_EQ(WorstMetricDiff(wide.instances[i].metrics, narrow.instances[i].metrics), 0.0) << i;
  }
  for (size_t r = 0; r < pb.record.size(); ++r) {
    ASSERT_EQ(wide.recordings[r].rows.size(), narrow.recordings[r].rows.size());
    EXPECT_EQ(std::memcmp(wide.recordings[r].rows.data(), narrow.recordings[r].rows.data(),
                          wide.recordings[r].rows.size() * sizeof(RecordRow)), 0);
  }
}

TEST(BatchedPath, StateIsAtMostTwoKilobytesPerInstance) {
  constexpr std::size_t kMaxBytesPerInstance = 2048;  // issue 3
  EXPECT_LE(BatchBytesPerInstance(), kMaxBytesPerInstance);
  EXPECT_GT(BatchBytesPerInstance(true), BatchBytesPerInstance());
  std::printf("batched path: %zu bytes per instance, %zu with disturbances\n", BatchBytesPerInstance(),
              BatchBytesPerInstance(true));
}

}  // namespace
}  // namespace ftq
