// A study as a model of the Monte-Carlo engine (ftq/monte_carlo.h): sample i is a pure function of
// (seed, i). Its parameter draws come from Rng(seed, i) in the canonical order of UncertainField,
// and its disturbance processes from seed NoiseSeed(seed), stream i, inside the simulator, so any
// sample replays alone, on any rank. The Sampler adds the study's column names.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftq/monte_carlo.h"
#include "ftq/params.h"
#include "ftq/verify/study.h"
#include "ftq/simulate.h"

namespace ftq::robustness {

/// One drawn number δ: a column of samples.csv and of the sensitivity matrix.
struct ParameterColumn {
  std::string name;          ///< "mass", "inertia_x", or "inertia" when one draw serves all axes
  UncertainField field;
  int axis = -1;             ///< 0, 1, 2 for one axis of a vector field; −1 for a scalar or common draw
  int parameter = 0;         ///< index into Study::uncertain
  bool relative = true;      ///< value = nominal · (1 + δ); false: value = nominal + δ
  double nominal = 0;        ///< the nominal value (axis 0 for a common draw)
  double spread = 0;         ///< Study spread of this column (half-width or σ)
  std::string unit() const;  ///< "1" for relative, the field's unit for absolute
};

class Sampler {
 public:
  /// `nominal` gives gains, trajectory, initial state and simulation options; `study` the
  /// perturbations (ParseStudy has checked them against this nominal plant).
  Sampler(Scenario nominal, Study study);

  const Scenario& nominal() const { return model_.nominal; }
  const Study& study() const { return study_; }
  /// The engine's model of the study.
  const MonteCarloModel& model() const { return model_; }
  const std::vector<ParameterColumn>& columns() const { return columns_; }

  /// δ of every column for sample `index`.
  std::vector<double> Draw(std::uint64_t index) const;

  /// Sample `index` ready for SimulateBatch: perturbed truth model, the controller's model
  /// (nominal or truth, Study::controller_model), disturbances with seed NoiseSeed(seed) and
  /// noise_stream = index.
  Instance MakeInstance(std::uint64_t index) const;

  /// The batch of samples [begin, end) (settling tolerances of the study, no recording).
  BatchProblem MakeProblem(long long begin, long long end) const;

 private:
  Study study_;
  MonteCarloModel model_;
  std::vector<ParameterColumn> columns_;
};

}  // namespace ftq::robustness
