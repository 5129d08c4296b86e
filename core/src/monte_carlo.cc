#include "ftq/monte_carlo.h"

#include <boost/math/special_functions/erf.hpp>
#include <boost/random/sobol.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ftq {

const std::array<const char*, kOffsetDims> kOffsetNames{
    "dx", "dy", "dz", "dvx", "dvy", "dvz", "dphi", "dtheta", "dpsi", "dp", "dq", "dr"};

namespace {

/// Largest double below 1: erf⁻¹ stays finite.
constexpr double kAlmostOne = 1.0 - 0x1.0p-53;

/// Rng stream of the Sobol digital shift (sample streams are the sample indices, far below it).
constexpr std::uint64_t kSobolShiftStream = 0xFFFFFFFFFFFF0001ULL;

/// U ∈ (0, 1) from the 53 high bits of a draw, centred in their cell.
double UnitFromBits(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

/// The four 3-vectors of an initial state or its sampling box, in offset order (Δp, Δv, ΔΘ, ΔΩ).
template <class S>
auto Parts(S& s) {
  return std::array{&s.position, &s.velocity, &s.attitude, &s.body_rates};
}

/// The standardised draw z of one parameter: 2U − 1, or N(0, 1) redrawn until |z| ≤ truncate
/// (acceptance ≥ 68 % for truncate ≥ 1, so the loop is short).
double StandardDraw(Rng& rng, const UncertainParameter& u) {
  if (u.distribution == Distribution::kUniform) return 2.0 * UnitFromBits(rng.NextU64()) - 1.0;
  for (;;) {
    const double z = rng.Normal();
    if (std::fabs(z) <= u.truncate) return z;
  }
}

}  // namespace

void InitialStateSampling::Validate(const std::string& p) const {
  RequireHalfWidths(position, p + ".position");
  RequireHalfWidths(velocity, p + ".velocity");
  RequireHalfWidths(attitude, p + ".attitude");
  RequireHalfWidths(body_rates, p + ".body_rates");
  RequireField(shells >= 0, p + ".shells", shells, "shells >= 0");
  if (shells > 0) {
    RequireField(shell_min > 0.0 && std::isfinite(shell_min), p + ".shell_min", shell_min, "shell_min > 0");
    RequireField(shell_max >= shell_min && std::isfinite(shell_max), p + ".shell_max", shell_max,
                 "shell_max >= shell_min");
  }
}

OffsetVector InitialStateSampling::HalfWidths() const {
  OffsetVector h{};
  const auto parts = Parts(*this);
  for (int i = 0; i < kOffsetDims; ++i) h[i] = (*parts[i / 3])[i % 3];
  if (shells > 0) h[0] = h[1] = h[2] = shell_max;
  return h;
}

OffsetVector UnitSample(const InitialStateSampling& s, std::uint64_t seed, std::uint64_t index, Rng& rng) {
  OffsetVector u{};
  if (s.mode == SampleMode::kUniform) {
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

int ShellOf(const InitialStateSampling& s, std::uint64_t index) {
  return s.shells > 0 ? static_cast<int>(index % static_cast<std::uint64_t>(s.shells)) : -1;
}

double ShellRadius(const InitialStateSampling& s, int shell) {
  if (s.shells <= 1) return s.shell_min;
  const double f = static_cast<double>(shell) / static_cast<double>(s.shells - 1);
  return s.shell_min * std::pow(s.shell_max / s.shell_min, f);
}

OffsetVector DrawOffsets(const InitialStateSampling& s, std::uint64_t seed, std::uint64_t index, Rng& rng) {
  const OffsetVector u = UnitSample(s, seed, index, rng);
  const OffsetVector h = s.HalfWidths();
  OffsetVector d{};
  for (int i = 0; i < kOffsetDims; ++i) d[i] = u[i] * h[i];
  if (s.shells > 0) {
    double g[3], norm_sq = 0.0;
    for (int i = 0; i < 3; ++i) {
      g[i] = std::sqrt(2.0) * boost::math::erf_inv(std::min(u[i], kAlmostOne));
      norm_sq += g[i] * g[i];
    }
    const double r = ShellRadius(s, ShellOf(s, index));
    const double norm = std::sqrt(norm_sq);
    for (int i = 0; i < 3; ++i) d[i] = norm > 0.0 ? r * g[i] / norm : (i == 0 ? r : 0.0);
  }
  return d;
}

OffsetVector SampleOffsets(const InitialStateSampling& s, std::uint64_t seed, std::uint64_t index) {
  Rng rng(seed, index);
  return DrawOffsets(s, seed, index, rng);
}

InitialState ApplyOffsets(const InitialState& base, const OffsetVector& d) {
  InitialState s = base;
  const auto parts = Parts(s);
  for (int i = 0; i < kOffsetDims; ++i) (*parts[i / 3])[i % 3] += d[i];
  return s;
}

const std::array<FieldInfo, kUncertainFieldCount>& UncertainFields() {
  static const std::array<FieldInfo, kUncertainFieldCount> fields{{
      {UncertainField::kMass, "mass", "kg", false, FieldInfo::kPositive},
      {UncertainField::kInertia, "inertia", "kg m^2", true, FieldInfo::kPositive},
      {UncertainField::kRotorInertia, "rotor_inertia", "kg m^2", false, FieldInfo::kNonNegative},
      {UncertainField::kThrustCoefficient, "thrust_coefficient", "N s^2", false, FieldInfo::kPositive},
      {UncertainField::kTorqueCoefficient, "torque_coefficient", "N m s^2", false,
       FieldInfo::kPositive},
      {UncertainField::kArmLength, "arm_length", "m", false, FieldInfo::kPositive},
      {UncertainField::kDragCoefficient, "drag_coefficient", "kg/m", false, FieldInfo::kNonNegative},
      {UncertainField::kMaxRotorSpeed, "max_rotor_speed", "rad/s", false, FieldInfo::kPositive},
      {UncertainField::kWindForce, "wind_force", "N", true, FieldInfo::kAny},
      {UncertainField::kBodyTorque, "body_torque", "N m", true, FieldInfo::kAny},
  }};
  return fields;
}

const FieldInfo& InfoOf(UncertainField f) { return UncertainFields()[static_cast<int>(f)]; }

double* FieldValues(PlantParams& p, UncertainField f) {
  switch (f) {
    case UncertainField::kMass: return &p.mass;
    case UncertainField::kInertia: return p.inertia.data();
    case UncertainField::kRotorInertia: return &p.rotor_inertia;
    case UncertainField::kThrustCoefficient: return &p.thrust_coefficient;
    case UncertainField::kTorqueCoefficient: return &p.torque_coefficient;
    case UncertainField::kArmLength: return &p.arm_length;
    case UncertainField::kDragCoefficient: return &p.drag_coefficient;
    case UncertainField::kMaxRotorSpeed: return &p.max_rotor_speed;
    case UncertainField::kWindForce: return p.wind_force.data();
    case UncertainField::kBodyTorque: return p.body_torque.data();
  }
  throw std::logic_error("unknown UncertainField");
}

const double* FieldValues(const PlantParams& p, UncertainField f) {
  return FieldValues(const_cast<PlantParams&>(p), f);
}

int UncertainParameter::draws() const { return InfoOf(field).vector && per_axis ? 3 : 1; }

int DrawCount(const std::vector<UncertainParameter>& parameters) {
  int n = 0;
  for (const UncertainParameter& u : parameters) n += u.draws();
  return n;
}

void DrawParameters(const std::vector<UncertainParameter>& parameters, Rng& rng, double* deltas) {
  int c = 0;
  for (const UncertainParameter& u : parameters) {
    for (int a = 0; a < u.draws(); ++a, ++c) deltas[c] = u.spread[a] * StandardDraw(rng, u);
  }
}

PlantParams PerturbPlant(const PlantParams& nominal, const std::vector<UncertainParameter>& parameters,
                         const double* deltas) {
  PlantParams p = nominal;
  int c = 0;
  for (const UncertainParameter& u : parameters) {
    double* v = FieldValues(p, u.field);
    const int n = InfoOf(u.field).vector ? 3 : 1;
    for (int a = 0; a < n; ++a) {
      const double d = deltas[c + (u.draws() == 3 ? a : 0)];
      // δ = 0 leaves the value bit-identical (x · 1 and x + 0 are exact)
      v[a] = u.relative ? v[a] * (1.0 + d) : v[a] + d;
    }
    c += u.draws();
  }
  return p;
}

std::uint64_t NoiseSeed(std::uint64_t seed) {
  return Mix64(seed ^ 0xD1B54A32D192ED03ULL) >> 11;  // 53 bits: exact as a double
}

SampleDraw DrawSample(const MonteCarloModel& m, std::uint64_t index) {
  SampleDraw d;
  d.index = index;
  Rng rng(m.seed, index);
  if (m.initial) {
    d.offsets = DrawOffsets(*m.initial, m.seed, index, rng);
    d.shell = ShellOf(*m.initial, index);
  }
  d.deltas.resize(static_cast<size_t>(DrawCount(m.parameters)));
  DrawParameters(m.parameters, rng, d.deltas.data());
  return d;
}

Instance SampleInstance(const MonteCarloModel& m, const SampleDraw& d) {
  Instance in = InstanceFromScenario(m.nominal);
  if (m.initial) in.initial = ApplyOffsets(m.nominal.initial, d.offsets);
  const PlantParams& truth = m.truth_plant ? *m.truth_plant : m.nominal.plant;
  if (!m.parameters.empty() || m.truth_plant) {
    in.plant = PerturbPlant(truth, m.parameters, d.deltas.data());
    if (m.controller_model == ControllerModel::kNominal) in.controller_model = m.nominal.plant;
  }
  if (m.disturbances) in.disturbances = *m.disturbances;
  in.noise_stream = d.index;
  return in;
}

BatchProblem SampleBatch(const MonteCarloModel& m, const std::vector<SampleDraw>& draws) {
  BatchProblem b = ProblemFromScenario(m.nominal, /*record=*/false);
  b.settling = m.settling;
  b.instances.clear();
  b.instances.reserve(draws.size());
  for (const SampleDraw& d : draws) b.instances.push_back(SampleInstance(m, d));
  return b;
}

long long RunMonteCarlo(const MonteCarloModel& m, long long begin, long long end,
                        const EngineOptions& options, const SampleSink& sink) {
  if (m.chunk < 1) throw std::invalid_argument("RunMonteCarlo: chunk must be >= 1");
  BatchOptions batch;
  batch.threads = options.threads;
  std::vector<SampleDraw> draws;
  for (long long first = begin; first < end; first += m.chunk) {
    const long long last = std::min(end, first + m.chunk);
    draws.clear();
    for (long long i = first; i < last; ++i) draws.push_back(DrawSample(m, static_cast<std::uint64_t>(i)));
    const BatchResult res = SimulateBatch(SampleBatch(m, draws), batch);
    for (size_t k = 0; k < draws.size(); ++k) sink(draws[k], res.instances[k]);
    if (options.progress) options.progress(last - begin);
  }
  return std::max(begin, end);
}

}  // namespace ftq
