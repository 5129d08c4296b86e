#include "ftq/verify/sampling.h"

#include <boost/math/special_functions/erf.hpp>
#include <boost/random/sobol.hpp>

#include <cmath>
#include <sstream>

#include "ftq/random.h"
#include "text.h"

namespace ftq::verify {

const std::array<const char*, kOffsetDims> kOffsetNames{
    "dx", "dy", "dz", "dvx", "dvy", "dvz", "dphi", "dtheta", "dpsi", "dp", "dq", "dr"};

namespace {

using internal::Num;

void RequireHalfWidths(const Vec3& v, const std::string& path) {
  for (int i = 0; i < 3; ++i) {
    if (!(v[i] >= 0.0 && std::isfinite(v[i]))) {
      throw FieldError(path, path + " = " + Num(v[i]) + " violates half-width >= 0 (component " +
                                 std::to_string(i) + ")");
    }
  }
}

/// Largest double below 1: u = 2U − 1 stays in [−1, 1) and erf⁻¹ stays finite.
constexpr double kAlmostOne = 1.0 - 0x1.0p-53;

double UnitFromBits(std::uint64_t bits) {
  // 53 high bits, centred in their cell so that 0 and 1 are never hit: U ∈ (0, 1).
  return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;
}

}  // namespace

void SamplingOptions::Validate(const std::string& p) const {
  RequireHalfWidths(position, p + ".position");
  RequireHalfWidths(velocity, p + ".velocity");
  RequireHalfWidths(attitude, p + ".attitude");
  RequireHalfWidths(body_rates, p + ".body_rates");
  if (shells < 0) {
    throw FieldError(p + ".shells", p + ".shells = " + std::to_string(shells) + " violates shells >= 0");
  }
  if (shells > 0) {
    if (!(shell_min > 0.0 && std::isfinite(shell_min))) {
      throw FieldError(p + ".shell_min", p + ".shell_min = " + Num(shell_min) + " violates shell_min > 0");
    }
    if (!(shell_max >= shell_min && std::isfinite(shell_max))) {
      throw FieldError(p + ".shell_max",
                       p + ".shell_max = " + Num(shell_max) + " violates shell_max >= shell_min");
    }
  }
}

OffsetVector SamplingOptions::HalfWidths() const {
  OffsetVector h{};
  for (int i = 0; i < 3; ++i) {
    h[i] = shells > 0 ? shell_max : position[i];
    h[3 + i] = velocity[i];
    h[6 + i] = attitude[i];
    h[9 + i] = body_rates[i];
  }
  return h;
}

OffsetVector UnitSample(const SamplingOptions& o, std::uint64_t seed, std::uint64_t index) {
  OffsetVector u{};
  if (o.mode == SampleMode::kUniform) {
    Rng rng(seed, index);
    for (double& v : u) v = 2.0 * UnitFromBits(rng.NextU64()) - 1.0;
    return u;
  }
  // Sobol: random access to point index + 1 (Boost's seed(n) jumps to point n by its Gray code).
  boost::random::sobol sobol(kOffsetDims);
  sobol.seed(index + 1);
  Rng shift(seed, kSobolShiftStream);
  for (double& v : u) {
    const std::uint64_t bits = static_cast<std::uint64_t>(sobol()) ^ shift.NextU64();
    v = 2.0 * UnitFromBits(bits) - 1.0;
  }
  return u;
}

int ShellOf(const SamplingOptions& o, std::uint64_t index) {
  return o.shells > 0 ? static_cast<int>(index % static_cast<std::uint64_t>(o.shells)) : -1;
}

double ShellRadius(const SamplingOptions& o, int shell) {
  if (o.shells <= 1) return o.shell_min;
  const double f = static_cast<double>(shell) / static_cast<double>(o.shells - 1);
  return o.shell_min * std::pow(o.shell_max / o.shell_min, f);
}

OffsetVector SampleOffsets(const SamplingOptions& o, std::uint64_t seed, std::uint64_t index) {
  const OffsetVector u = UnitSample(o, seed, index);
  const OffsetVector h = o.HalfWidths();
  OffsetVector d{};
  for (int i = 0; i < kOffsetDims; ++i) d[i] = u[i] * h[i];
  if (o.shells > 0) {
    double g[3], norm_sq = 0.0;
    for (int i = 0; i < 3; ++i) {
      g[i] = std::sqrt(2.0) * boost::math::erf_inv(std::min(u[i], kAlmostOne));
      norm_sq += g[i] * g[i];
    }
    const double r = ShellRadius(o, ShellOf(o, index));
    const double norm = std::sqrt(norm_sq);
    for (int i = 0; i < 3; ++i) d[i] = norm > 0.0 ? r * g[i] / norm : (i == 0 ? r : 0.0);
  }
  return d;
}

InitialState ApplyOffsets(const InitialState& base, const OffsetVector& d) {
  InitialState s = base;
  for (int i = 0; i < 3; ++i) {
    s.position[i] += d[i];
    s.velocity[i] += d[3 + i];
    s.attitude[i] += d[6 + i];
    s.body_rates[i] += d[9 + i];
  }
  return s;
}

OffsetVector OffsetsBetween(const InitialState& base, const InitialState& s) {
  OffsetVector d{};
  for (int i = 0; i < 3; ++i) {
    d[i] = s.position[i] - base.position[i];
    d[3 + i] = s.velocity[i] - base.velocity[i];
    d[6 + i] = s.attitude[i] - base.attitude[i];
    d[9 + i] = s.body_rates[i] - base.body_rates[i];
  }
  return d;
}

}  // namespace ftq::verify
