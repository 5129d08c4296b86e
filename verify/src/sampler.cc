#include "ftq/verify/sampler.h"

#include <cmath>

#include "ftq/random.h"

namespace ftq::robustness {
namespace {

/// The standardised draw z of one column (see study.h): U[−1, 1), or N(0, 1) redrawn until
/// |z| ≤ truncate (acceptance ≥ 68 % for truncate ≥ 1, so the loop is short).
double StandardDraw(Rng& rng, const UncertainParameter& u) {
  if (u.distribution == Distribution::kUniform) return rng.Uniform(-1.0, 1.0);
  for (;;) {
    const double z = rng.Normal();
    if (std::fabs(z) <= u.truncate) return z;
  }
}

constexpr const char* kAxisSuffix[3] = {"_x", "_y", "_z"};

}  // namespace

std::string ParameterColumn::unit() const { return relative ? "1" : InfoOf(field).unit; }

Sampler::Sampler(Scenario nominal, Study study)
    : nominal_(std::move(nominal)), study_(std::move(study)) {
  for (int p = 0; p < static_cast<int>(study_.uncertain.size()); ++p) {
    const UncertainParameter& u = study_.uncertain[p];
    const FieldInfo& info = InfoOf(u.field);
    const double* nominal_values = FieldValues(study_.plant, u.field);
    for (int a = 0; a < u.draws(); ++a) {
      ParameterColumn c;
      c.field = u.field;
      c.parameter = p;
      c.relative = u.relative;
      c.axis = u.draws() == 3 ? a : -1;
      c.name = std::string(info.key) + (c.axis >= 0 ? kAxisSuffix[a] : "");
      c.nominal = nominal_values[a];
      c.spread = u.spread[a];
      columns_.push_back(std::move(c));
    }
  }
}

void Sampler::Draw(std::uint64_t index, double* deltas) const {
  Rng rng(study_.seed, index);
  int c = 0;
  for (const UncertainParameter& u : study_.uncertain) {
    for (int a = 0; a < u.draws(); ++a, ++c) deltas[c] = u.spread[a] * StandardDraw(rng, u);
  }
}

std::vector<double> Sampler::Draw(std::uint64_t index) const {
  std::vector<double> d(columns_.size());
  Draw(index, d.data());
  return d;
}

PlantParams Sampler::Perturb(const double* deltas) const {
  PlantParams p = study_.plant;
  int c = 0;
  for (const UncertainParameter& u : study_.uncertain) {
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

Instance Sampler::MakeInstance(std::uint64_t index) const {
  const std::vector<double> d = Draw(index);
  Instance in = InstanceFromScenario(nominal_);
  in.plant = Perturb(d.data());
  if (study_.controller_model == ControllerModel::kNominal) in.controller_model = nominal_.plant;
  in.disturbances = study_.disturbances;
  in.disturbances.seed = static_cast<double>(NoiseSeed(study_.seed));
  in.noise_stream = index;
  return in;
}

BatchProblem Sampler::MakeProblem(long long begin, long long end) const {
  BatchProblem pb;
  pb.simulation = nominal_.simulation;
  pb.trajectories = {nominal_.trajectory};
  pb.settling = study_.settling;
  pb.instances.reserve(static_cast<size_t>(end - begin));
  for (long long i = begin; i < end; ++i) pb.instances.push_back(MakeInstance(i));
  return pb;
}

}  // namespace ftq::robustness
