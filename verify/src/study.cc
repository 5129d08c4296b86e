#include "ftq/verify/study.h"

#include "ftq/limits.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftq/random.h"
#include "ftq/format.h"
#include "ftq/metric_table.h"
#include "ftq/yaml_fields.h"

namespace ftq::robustness {
namespace {

std::string Num(double x) { return FormatNumber(x); }

const char* const kTopKeys[] = {"name",         "samples",  "seed",    "controller_model",
                                "uncertain",    "plant",    "disturbances", "success",
                                "settling",     "worst",    "chunk_size"};

/// Largest |z| of the standardised draw: 1 for uniform, `truncate` for normal.
double MaxStandardDraw(const UncertainParameter& u) {
  return u.distribution == Distribution::kUniform ? 1.0 : u.truncate;
}

UncertainParameter ReadUncertain(const YAML::Node& node, const FieldInfo& info,
                                 const std::string& path, const PlantParams& plant,
                                 const YamlSource& src) {
  RequireMap(node, path, src);
  std::vector<std::string> known{"distribution", "relative", "absolute", "truncate"};
  if (info.vector) known.push_back("per_axis");
  CheckKeys(node, path, known, src);

  UncertainParameter u;
  u.field = info.field;
  u.where = src.Where(node, path);
  if (const auto n = ChildOf(node, "distribution", path + ".distribution", src)) {
    u.distribution = ReadEnum<Distribution>(*n, path + ".distribution", src, kDistributionNames);
  }
  const auto rel = ChildOf(node, "relative", path + ".relative", src);
  const auto abs = ChildOf(node, "absolute", path + ".absolute", src);
  if (rel && abs) {
    src.Fail(*abs, path, path + ": give either relative or absolute, not both");
  }
  if (!rel && !abs) {
    src.Fail(node, path, path + ": missing the spread (relative: fraction of nominal, or absolute: " +
                             std::string(info.unit) + ")");
  }
  u.relative = rel.has_value();
  const YAML::Node spread_node = rel ? *rel : *abs;
  const std::string spread_path = path + (rel ? ".relative" : ".absolute");
  if (const auto n = ChildOf(node, "per_axis", path + ".per_axis", src)) {
    u.per_axis = ReadBool(*n, path + ".per_axis", src);
  }
  if (info.vector) {
    u.spread = ReadVec3(spread_node, spread_path, src);
    if (!u.per_axis && !(u.spread[0] == u.spread[1] && u.spread[1] == u.spread[2])) {
      src.Fail(spread_node, spread_path,
               spread_path + " = " + Describe(spread_node) +
                   ": per_axis: false draws one value for all three axes, so give one spread");
    }
  } else {
    const double s = ReadDouble(spread_node, spread_path, src);
    u.spread = {s, 0.0, 0.0};
  }
  for (int a = 0; a < (info.vector ? 3 : 1); ++a) {
    if (!(u.spread[a] >= 0.0) || !std::isfinite(u.spread[a])) {
      src.Fail(spread_node, spread_path,
               spread_path + " = " + Num(u.spread[a]) + ": a spread must be finite and >= 0");
    }
  }
  if (const auto n = ChildOf(node, "truncate", path + ".truncate", src)) {
    if (u.distribution != Distribution::kNormal) {
      src.Fail(*n, path + ".truncate", path + ".truncate applies to distribution: normal only");
    }
    u.truncate = ReadDouble(*n, path + ".truncate", src);
    if (!(u.truncate > 0.0) || !std::isfinite(u.truncate)) {
      src.Fail(*n, path + ".truncate",
               path + ".truncate = " + Num(u.truncate) + ": expected a finite number > 0 [sigma]");
    }
  }

  // The perturbed value must keep the sign rule of PlantParams::Validate for every possible draw.
  const double* nominal = FieldValues(plant, info.field);
  const double zmax = MaxStandardDraw(u);
  for (int a = 0; a < (info.vector ? 3 : 1); ++a) {
    const double worst = u.spread[a] * zmax;  // largest |δ| a draw can give
    const std::string at = info.vector ? " (axis " + std::to_string(a) + ")" : "";
    if (u.relative) {
      if (nominal[a] == 0.0 && u.spread[a] > 0.0) {
        src.Fail(spread_node, spread_path,
                 spread_path + " = " + Num(u.spread[a]) + at + ": the nominal value is 0, so a " +
                     "relative spread perturbs nothing; use absolute (in " + info.unit + ")");
      }
      const bool ok = info.sign == FieldInfo::kPositive    ? worst < 1.0
                      : info.sign == FieldInfo::kNonNegative ? worst <= 1.0
                                                             : true;
      if (!ok) {
        src.Fail(spread_node, spread_path,
                 spread_path + " = " + Num(u.spread[a]) + at + ": a draw of -" + Num(worst) +
                     " (relative) would make " + info.key +
                     (info.sign == FieldInfo::kPositive ? " <= 0" : " < 0") +
                     "; keep the largest relative draw below 1");
      }
    } else {
      const double lowest = nominal[a] - worst;
      const bool ok = info.sign == FieldInfo::kPositive    ? lowest > 0.0
                      : info.sign == FieldInfo::kNonNegative ? lowest >= 0.0
                                                             : true;
      if (!ok) {
        src.Fail(spread_node, spread_path,
                 spread_path + " = " + Num(u.spread[a]) + at + ": the nominal " + Num(nominal[a]) +
                     " minus the largest draw " + Num(worst) + " would make " + info.key +
                     (info.sign == FieldInfo::kPositive ? " <= 0" : " < 0"));
      }
    }
  }
  return u;
}

}  // namespace

Study ParseStudy(const std::string& text, const std::string& file, const Scenario& nominal) {
  const YamlSource src{file, {}};
  const YAML::Node root = LoadYamlText(text, file);
  RequireMap(root, "", src);
  CheckKeys(root, "", std::vector<std::string>(std::begin(kTopKeys), std::end(kTopKeys)), src);

  Study st;
  st.file = file;
  st.plant = nominal.plant;
  st.disturbances = nominal.disturbances;
  if (const auto n = ChildOf(root, "name", "name", src)) st.name = ReadString(*n, "name", src);
  if (const auto n = ChildOf(root, "samples", "samples", src)) {
    st.samples = ReadInteger(*n, "samples", src);
    if (st.samples < 1) src.Fail(*n, "samples", "samples = " + Describe(*n) + ": expected >= 1");
    if (!WithinLimit(kMaxSamples, static_cast<double>(st.samples))) {
      src.Fail(*n, "samples", "samples = " + Describe(*n) + " violates " + LimitRule(kMaxSamples, "samples"));
    }
  }
  if (const auto n = ChildOf(root, "seed", "seed", src)) {
    const long long seed = ReadInteger(*n, "seed", src);
    if (seed < 0) src.Fail(*n, "seed", "seed = " + Describe(*n) + ": expected a whole number >= 0");
    st.seed = static_cast<std::uint64_t>(seed);
  }
  if (const auto n = ChildOf(root, "controller_model", "controller_model", src)) {
    st.controller_model =
        ReadEnum<ControllerModel>(*n, "controller_model", src, kControllerModelNames);
  }
  if (const auto n = ChildOf(root, "chunk_size", "chunk_size", src)) {
    st.chunk_size = ReadInteger(*n, "chunk_size", src);
    if (st.chunk_size < 1) {
      src.Fail(*n, "chunk_size", "chunk_size = " + Describe(*n) + ": expected >= 1");
    }
  }

  // Fixed changes of the truth model, then the random processes: the core's field lists.
  if (const auto n = ChildOf(root, "plant", "plant", src)) {
    RequireMap(*n, "plant", src);
    YamlReader reader(*n, "plant", src);
    VisitPlant(reader, st.plant);
    reader.Finish();
  }
  if (const auto n = ChildOf(root, "disturbances", "disturbances", src)) {
    RequireMap(*n, "disturbances", src);
    if (const auto s = ChildOf(*n, "seed", "disturbances.seed", src)) {
      src.Fail(*s, "disturbances.seed",
               "disturbances.seed: a study draws every sample's noise from its own stream of the "
               "study seed (--seed); remove this key");
    }
    YamlReader reader(*n, "disturbances", src);
    VisitDisturbances(reader, st.disturbances);
    reader.Finish();
  }
  try {
    st.plant.Validate("plant");
    DisturbanceParams d = st.disturbances;
    d.seed = 0;  // replaced per sample
    d.Validate("disturbances");
  } catch (const FieldError& e) {
    src.Fail(NodeAt(root, e.path()), e.path(), e.what());
  }

  if (const auto n = ChildOf(root, "uncertain", "uncertain", src)) {
    RequireMap(*n, "uncertain", src);
    std::vector<std::string> keys;
    for (const FieldInfo& f : UncertainFields()) keys.push_back(f.key);
    CheckKeys(*n, "uncertain", keys, src);
    for (const FieldInfo& f : UncertainFields()) {  // canonical order
      const std::string path = std::string("uncertain.") + f.key;
      int seen = 0;
      for (const auto& kv : *n) seen += kv.first.Scalar() == f.key;
      if (seen > 1) src.Fail(*n, path, path + " appears " + std::to_string(seen) + " times");
      if (const auto entry = ChildOf(*n, f.key, path, src)) {
        st.uncertain.push_back(ReadUncertain(*entry, f, path, st.plant, src));
      }
    }
  }

  if (const auto n = ChildOf(root, "success", "success", src)) {
    RequireMap(*n, "success", src);
    std::vector<std::string> keys{"position_settled", "attitude_settled"};
    for (const MetricDef& m : MetricTable()) keys.push_back(m.name);
    CheckKeys(*n, "success", keys, src);
    for (const auto& kv : *n) {
      const std::string key = kv.first.Scalar();
      const std::string path = "success." + key;
      if (kv.second.IsNull()) src.Fail(kv.first, path, path + " has no value");
      if (key == "position_settled") {
        st.success.position_settled = ReadBool(kv.second, path, src);
      } else if (key == "attitude_settled") {
        st.success.attitude_settled = ReadBool(kv.second, path, src);
      } else {
        const double bound = ReadDouble(kv.second, path, src);
        if (!std::isfinite(bound)) {
          src.Fail(kv.second, path, path + " = " + Describe(kv.second) + ": expected a finite bound");
        }
        st.success.bounds.emplace_back(MetricIndex(key), bound);
      }
    }
  }

  if (const auto n = ChildOf(root, "settling", "settling", src)) {
    RequireMap(*n, "settling", src);
    CheckKeys(*n, "settling", {"position", "attitude"}, src);
    const std::pair<const char*, double*> fields[] = {{"position", &st.settling.position},
                                                      {"attitude", &st.settling.attitude}};
    for (const auto& [key, value] : fields) {
      const std::string path = JoinKey("settling", key);
      if (const auto c = ChildOf(*n, key, path, src)) {
        *value = ReadDouble(*c, path, src);
        if (!(*value > 0.0) || !std::isfinite(*value)) {
          src.Fail(*c, path, path + " = " + Describe(*c) + ": expected a tolerance > 0");
        }
      }
    }
  }

  if (const auto n = ChildOf(root, "worst", "worst", src)) {
    RequireMap(*n, "worst", src);
    CheckKeys(*n, "worst", {"count", "metric"}, src);
    if (const auto c = ChildOf(*n, "count", "worst.count", src)) {
      const long long count = ReadInteger(*c, "worst.count", src);
      if (count < 0 || count > 1000) {
        src.Fail(*c, "worst.count", "worst.count = " + Describe(*c) + ": expected 0 .. 1000");
      }
      st.worst_count = static_cast<int>(count);
    }
    if (const auto c = ChildOf(*n, "metric", "worst.metric", src)) {
      const std::string name = ReadString(*c, "worst.metric", src);
      st.worst_metric = MetricIndex(name);
      if (st.worst_metric < 0) {
        src.Fail(*c, "worst.metric", "worst.metric = '" + name + "': not one of " + MetricNames());
      }
    }
  }
  return st;
}

Study LoadStudy(const std::string& path, const Scenario& nominal) {
  return ParseStudy(ReadTextFile(path), path, nominal);
}

}  // namespace ftq::robustness
