#include "ftq/verify/sampler.h"

namespace ftq::robustness {

std::string ParameterColumn::unit() const { return relative ? "1" : InfoOf(field).unit; }

Sampler::Sampler(Scenario nominal, Study study) : study_(std::move(study)) {
  model_.nominal = std::move(nominal);
  model_.seed = study_.seed;
  model_.parameters = study_.uncertain;
  model_.truth_plant = study_.plant;
  model_.controller_model = study_.controller_model;
  model_.disturbances = study_.disturbances;
  model_.disturbances->seed = static_cast<double>(NoiseSeed(study_.seed));
  model_.settling = study_.settling;
  model_.chunk = study_.chunk_size;
  constexpr const char* kAxisSuffix[3] = {"_x", "_y", "_z"};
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

std::vector<double> Sampler::Draw(std::uint64_t index) const { return DrawSample(model_, index).deltas; }

Instance Sampler::MakeInstance(std::uint64_t index) const {
  return SampleInstance(model_, DrawSample(model_, index));
}

BatchProblem Sampler::MakeProblem(long long begin, long long end) const {
  std::vector<SampleDraw> draws;
  for (long long i = begin; i < end; ++i) draws.push_back(DrawSample(model_, static_cast<std::uint64_t>(i)));
  return SampleBatch(model_, draws);
}

}  // namespace ftq::robustness
