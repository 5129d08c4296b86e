// Study files: which plant parameters are uncertain, which disturbances act, and what counts as a
// success (docs/montecarlo-reference.md documents every key).
//
// An uncertain parameter p of the truth model is drawn per sample as
//   relative:  p = p_nominal · (1 + δ)      absolute:  p = p_nominal + δ
// with δ = spread · z and z a standardised draw:
//   uniform:   z = 2U − 1 ∈ (−1, 1)          (δ spans ±spread; standard deviation spread/√3)
//   normal:    z ~ N(0, 1) truncated to |z| ≤ truncate, by redrawing
//              (standard deviation spread · sqrt(1 − 2 c φ(c) / (2Φ(c) − 1)), c = truncate).
// The controller keeps the nominal model (`controller_model: nominal`, the default), so the
// perturbation is a model error it does not know of; `controller_model: truth` hands it the
// perturbed mass and inertia instead (isolating the disturbances).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ftq/metric_table.h"
#include "ftq/monte_carlo.h"
#include "ftq/params.h"
#include "ftq/simulate.h"
#include "ftq/yaml_fields.h"

// The perturbation model's types (UncertainParameter, Distribution, ...) live with the engine
// (ftq/monte_carlo.h).
namespace ftq::robustness {

/// A sample succeeds when it did not diverge, every bound holds (metric ≤ bound) and the
/// required settling happened.
struct SuccessCriteria {
  /// bounds[k]: upper bound on MetricTable()[k], absent = none. Finite.
  std::array<std::optional<double>, kMetricCount> bounds{};
  bool position_settled = false;
  bool attitude_settled = false;
  void Validate(const std::string& prefix = "success") const;
};

/// One entry of the file's `uncertain:` section as written (the field is its key): which spread
/// keys it gives. Parameter() is what it means; Validate() the rules that only the file form shows.
struct UncertainEntry {
  UncertainField field = UncertainField::kMass;
  Distribution distribution = Distribution::kUniform;
  std::optional<Vec3> relative;    ///< fraction of nominal; a scalar field uses [0]
  std::optional<Vec3> absolute;    ///< in the field's unit; exactly one of relative, absolute
  std::optional<double> truncate;  ///< [σ], distribution: normal only (default 3)
  bool per_axis = true;            ///< vector fields only
  /// Exactly one of relative, absolute; truncate only for normal. `path` is "uncertain.mass".
  void Validate(const std::string& path) const;
  UncertainParameter Parameter() const;
};

struct Study {
  std::string name = "study";
  std::string file;                     ///< where it was read from (for the replay command)
  long long samples = 1000;             ///< default of --samples, ≥ 1
  std::uint64_t seed = 1;               ///< default of --seed
  std::vector<UncertainParameter> uncertain;  ///< in canonical order, at most one per field
  /// The truth model before perturbation: the scenario's plant with the study's `plant:` section
  /// applied on top (fixed model errors, actuator limits, gyro model, constant wind).
  PlantParams plant;
  /// The scenario's disturbances with the study's `disturbances:` section on top. Its seed is not
  /// used: every sample's noise comes from NoiseSeed(seed) and stream = sample index.
  DisturbanceParams disturbances;
  ControllerModel controller_model = ControllerModel::kNominal;
  SuccessCriteria success;
  SettlingTolerances settling;
  int worst_count = 10;                 ///< worst samples listed in report.json, 0 .. 1000
  int worst_metric = 1;                 ///< index into MetricTable() ranking the worst; 1 = max_position_error
  long long chunk_size = 1024;          ///< samples simulated per SimulateBatch call, ≥ 1
  /// Every rule, each uncertain parameter against `plant` (no possible draw breaks the sign rule of
  /// PlantParams::Validate). Throws FieldError whose path is the dotted key ("uncertain.mass.relative").
  void Validate() const;
};

// ---- field lists --------------------------------------------------------------------------------
// docs/montecarlo-reference.md documents every key. The study's `uncertain:` section is read into
// UncertainEntry values (file form), in canonical UncertainFields() order whatever the file's; the
// report echoes the draws instead (ParameterColumn), so that section has no writer.

/// MetricTable()'s names, for Enum (worst.metric).
const std::array<const char*, kMetricCount>& MetricNameList();

template <class V, class S> void VisitSuccess(V& v, S& s) {
  v.Field("position_settled", s.position_settled);
  v.Field("attitude_settled", s.attitude_settled);
  for (int k = 0; k < kMetricCount; ++k) v.Field(MetricTable()[k].name, s.bounds[k]);
}

template <class V, class S> void VisitSettling(V& v, S& s) {
  v.Field("position", s.position);
  v.Field("attitude", s.attitude);
}

/// A spread key: one number for a scalar field, a vec3 for a vector field; absent stays absent.
template <class V> void ReadSpread(V& v, const char* key, std::optional<Vec3>& spread, bool vector) {
  Vec3 x{0, 0, 0};
  if (vector) v.Field(key, x); else v.Field(key, x[0]);
  if (v.Has(key)) spread = x;
}

template <class V> void ReadUncertainEntry(V& v, UncertainEntry& e) {
  const bool vector = InfoOf(e.field).vector;
  v.Enum("distribution", e.distribution, kDistributionNames);
  ReadSpread(v, "relative", e.relative, vector);
  ReadSpread(v, "absolute", e.absolute, vector);
  v.Field("truncate", e.truncate);
  if (vector) v.Field("per_axis", e.per_axis);
}

/// The whole study file; `uncertain` receives the `uncertain:` entries (Study::uncertain is what
/// they mean, filled by ParseStudy after their rules).
template <class V> void ReadStudy(V& v, Study& s, std::vector<UncertainEntry>& uncertain) {
  v.Field("name", s.name);
  v.Field("samples", s.samples);
  v.Field("seed", s.seed);
  v.Enum("controller_model", s.controller_model, kControllerModelNames);
  v.Field("chunk_size", s.chunk_size);
  v.Section("uncertain", [&](V& c) {
    for (const FieldInfo& f : UncertainFields()) {  // canonical order
      c.Section(f.key, [&](V& e) {
        UncertainEntry& entry = uncertain.emplace_back();
        entry.field = f.field;
        ReadUncertainEntry(e, entry);
      });
    }
  });
  v.Section("plant", [&](V& c) { VisitPlant(c, s.plant); });
  v.Section("disturbances", [&](V& c) { VisitDisturbances(c, s.disturbances); });
  v.Section("success", [&](V& c) { VisitSuccess(c, s.success); });
  v.Section("settling", [&](V& c) { VisitSettling(c, s.settling); });
  v.Section("worst", [&](V& c) {
    c.Field("count", s.worst_count);
    c.Enum("metric", s.worst_metric, MetricNameList());
  });
}

/// Reads a study. `nominal` is the scenario the study perturbs (its plant and disturbances are the
/// starting values of the `plant:` and `disturbances:` sections, and relative spreads of a zero
/// nominal value are rejected). `flags` are the command's --samples and --seed (StudyFlags), so a
/// message about them names the flag. Throws ConfigError "FILE:LINE: key = value violates rule"
/// ("--samples: ..." for a flag's value).
Study ParseStudy(const std::string& text, const std::string& file, const Scenario& nominal,
                 const std::vector<FlagValue>& flags = {});
Study LoadStudy(const std::string& path, const Scenario& nominal,
                const std::vector<FlagValue>& flags = {});
/// `ftquad montecarlo --samples N --seed S` as the study keys they set (absent: none).
std::vector<FlagValue> StudyFlags(std::optional<long long> samples, std::optional<long long> seed);

}  // namespace ftq::robustness
