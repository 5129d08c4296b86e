#include "ftq/verify/study.h"

#include <cmath>

#include "ftq/format.h"
#include "ftq/limits.h"

namespace ftq::robustness {
namespace {

std::string Num(double x) { return FormatNumber(x); }

std::string Vec3Text(const Vec3& v) {
  std::string s = "[";  // appended, not "[" + ...: GCC 12 warns falsely (-Wrestrict) on that
  for (int a = 0; a < 3; ++a) s += (a ? ", " : "") + Num(v[a]);
  return s + "]";
}

/// "uncertain.mass.relative" (scalar field) or "uncertain.inertia.relative[1]" (one axis).
std::string AxisPath(const std::string& path, const FieldInfo& info, int axis) {
  return info.vector ? path + "[" + std::to_string(axis) + "]" : path;
}

/// The rules of one parameter's spreads: finite and ≥ 0, one spread when all axes share a draw, a
/// relative spread only of a non-zero nominal value, and no possible draw breaking the sign rule of
/// PlantParams::Validate. δ = spread · z with |z| ≤ 1 (uniform) or ≤ truncate (normal).
void ValidateUncertain(const UncertainParameter& u, const PlantParams& plant) {
  const FieldInfo& info = InfoOf(u.field);
  const std::string entry = std::string("uncertain.") + info.key;
  const char* const kind = u.relative ? "relative" : "absolute";
  const std::string path = entry + "." + kind;
  const bool normal = u.distribution == Distribution::kNormal;
  if (normal) {
    RequireField(u.truncate > 0.0 && std::isfinite(u.truncate), entry + ".truncate", u.truncate,
                 "truncate > 0 [sigma]");
  }
  if (info.vector && !u.per_axis) {
    RequireFieldText(u.spread[0] == u.spread[1] && u.spread[1] == u.spread[2], path,
                     Vec3Text(u.spread),
                     "one spread for all three axes (per_axis: false draws one value)");
  }
  const double zmax = normal ? u.truncate : 1.0;  // largest |z| of the standardised draw
  const std::string factor = normal ? Num(u.truncate) + " x " + kind : std::string(kind);
  const double* nominal = FieldValues(plant, u.field);
  const char* const broken = info.sign == FieldInfo::kPositive ? " <= 0" : " < 0";
  for (int a = 0; a < (info.vector ? 3 : 1); ++a) {
    const double s = u.spread[a];
    const std::string at = AxisPath(path, info, a);
    RequireField(s >= 0.0 && std::isfinite(s), at, s, std::string(kind) + " >= 0 and finite");
    const double worst = s * zmax;  // largest |δ| a draw can give
    if (u.relative) {
      RequireField(nominal[a] != 0.0 || s == 0.0, at, s,
                   "relative = 0 where the nominal " + std::string(info.key) +
                       " is 0 (a relative spread perturbs nothing; use absolute, in " + info.unit + ")");
    }
    if (info.sign == FieldInfo::kAny) continue;
    const bool strict = info.sign == FieldInfo::kPositive;
    const double limit = u.relative ? 1.0 : nominal[a];  // the largest |δ| that keeps the sign
    const std::string rule = factor + (strict ? " < " : " <= ") +
                             (u.relative ? "1" : Num(limit) + ", the nominal " + info.key) +
                             " (a draw of -" + Num(worst) + " would make " + info.key + broken + ")";
    RequireField(strict ? worst < limit : worst <= limit, at, s, rule);
  }
}

}  // namespace

const std::array<const char*, kMetricCount>& MetricNameList() {
  static const std::array<const char*, kMetricCount> names = [] {
    std::array<const char*, kMetricCount> n{};
    for (int k = 0; k < kMetricCount; ++k) n[k] = MetricTable()[k].name;
    return n;
  }();
  return names;
}

void SuccessCriteria::Validate(const std::string& prefix) const {
  for (int k = 0; k < kMetricCount; ++k) {
    if (bounds[k]) {
      RequireField(std::isfinite(*bounds[k]), prefix + "." + MetricTable()[k].name, *bounds[k],
                   "a finite bound");
    }
  }
}

void UncertainEntry::Validate(const std::string& path) const {
  const FieldInfo& info = InfoOf(field);
  RequireFieldText(relative.has_value() || absolute.has_value(), path, "(no spread)",
                   path + " gives relative (a fraction of nominal) or absolute (in " + info.unit + ")");
  if (relative && absolute) {
    RequireFieldText(false, path + ".absolute", info.vector ? Vec3Text(*absolute) : Num((*absolute)[0]),
                     "exactly one of relative, absolute (relative is given too)");
  }
  if (truncate) {
    RequireField(distribution == Distribution::kNormal, path + ".truncate", *truncate,
                 "truncate applies to distribution: normal only");
  }
}

UncertainParameter UncertainEntry::Parameter() const {
  UncertainParameter u;
  u.field = field;
  u.distribution = distribution;
  u.relative = relative.has_value();
  u.spread = relative ? *relative : *absolute;
  if (truncate) u.truncate = *truncate;
  u.per_axis = per_axis;
  return u;
}

void Study::Validate() const {
  RequireField(samples >= 1, "samples", samples, "samples >= 1");
  RequireField(WithinLimit(kMaxSamples, static_cast<double>(samples)), "samples", samples,
               LimitRule(kMaxSamples, "samples"));
  RequireField(chunk_size >= 1, "chunk_size", chunk_size, "chunk_size >= 1");
  plant.Validate("plant");
  DisturbanceParams d = disturbances;
  d.seed = 0;  // replaced per sample
  d.Validate("disturbances");
  for (const UncertainParameter& u : uncertain) ValidateUncertain(u, plant);
  success.Validate("success");
  settling.Validate("settling");
  RequireField(worst_count >= 0 && worst_count <= 1000, "worst.count", worst_count,
               "0 <= worst.count <= 1000");
}

Study ParseStudy(const std::string& text, const std::string& file, const Scenario& nominal,
                 const std::vector<FlagValue>& flags) {
  const ConfigDocument doc(text, file, {{}, flags, "--set"});
  const YAML::Node seed = NodeAt(doc.root(), "disturbances.seed");
  if (seed.IsDefined()) {
    doc.Fail("disturbances.seed",
             Violation("disturbances.seed", Describe(seed),
                       "a study's disturbances have no seed: sample i's noise is stream i of the "
                       "study seed (--seed); remove this key"));
  }
  Study st;
  st.file = file;
  st.plant = nominal.plant;
  st.disturbances = nominal.disturbances;
  std::vector<UncertainEntry> entries;
  doc.Read(st, [&](YamlReader& r, Study& s) { ReadStudy(r, s, entries); });
  for (const UncertainEntry& e : entries) {
    const std::string path = std::string("uncertain.") + InfoOf(e.field).key;
    doc.Check([&] { e.Validate(path); });
    st.uncertain.push_back(e.Parameter());
    st.uncertain.back().where = doc.Where(path);
  }
  doc.Check([&] { st.Validate(); });
  return st;
}

Study LoadStudy(const std::string& path, const Scenario& nominal, const std::vector<FlagValue>& flags) {
  return ParseStudy(ReadTextFile(path), path, nominal, flags);
}

std::vector<FlagValue> StudyFlags(std::optional<long long> samples, std::optional<long long> seed) {
  std::vector<FlagValue> f;
  if (samples) f.push_back({"--samples", "samples=" + std::to_string(*samples)});
  if (seed) f.push_back({"--seed", "seed=" + std::to_string(*seed)});
  return f;
}

}  // namespace ftq::robustness
