#include "ftq/verify/robustness_study.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "ftq/json_fields.h"
#include "ftq/result_record.h"
#include "ftq/scenario_io.h"

namespace ftq::robustness {
namespace {

nlohmann::json PlantJson(const PlantParams& p) {
  return ToJson(p, [](JsonWriter& w, const PlantParams& x) { VisitPlant(w, x); });
}

/// Up to `k` (column, ρ) of one sensitivity row, largest |ρ| first, ties by column.
nlohmann::json TopOfRow(const std::vector<std::optional<double>>& row,
                        const std::vector<ParameterColumn>& cols, int k) {
  std::vector<int> idx;
  for (int c = 0; c < static_cast<int>(row.size()); ++c) {
    if (row[c]) idx.push_back(c);
  }
  std::stable_sort(idx.begin(), idx.end(),
                   [&](int a, int b) { return std::fabs(*row[a]) > std::fabs(*row[b]); });
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < std::min<int>(k, static_cast<int>(idx.size())); ++i) {
    out.push_back({{"parameter", cols[idx[i]].name}, {"rho", *row[idx[i]]}});
  }
  return out;
}

}  // namespace

void StreamSamples(const Sampler& sampler, long long begin, long long end, const RunOptions& options,
                   const ResultSink& sink) {
  RunMonteCarlo(sampler.model(), begin, end, options, [&](const SampleDraw& d, const InstanceResult& r) {
    sink(static_cast<long long>(d.index), r);
  });
}

std::vector<InstanceResult> RunSamples(const Sampler& sampler, long long begin, long long end,
                                       const RunOptions& options) {
  std::vector<InstanceResult> out;
  out.reserve(static_cast<size_t>(std::max(0LL, end - begin)));
  StreamSamples(sampler, begin, end, options, [&](long long, const InstanceResult& r) { out.push_back(r); });
  return out;
}

bool Succeeded(const InstanceResult& r, const SuccessCriteria& c) {
  if (r.diverged()) return false;
  for (int k = 0; k < kMetricCount; ++k) {
    if (!c.bounds[k]) continue;
    const auto v = MetricValue(r.metrics, k);  // a settling time not reached fails its bound
    if (!v || !(*v <= *c.bounds[k])) return false;
  }
  if (c.position_settled && !r.metrics.position_settled) return false;
  if (c.attitude_settled && !r.metrics.attitude_settled) return false;
  return true;
}

std::vector<long long> Worst(const Sampler& sampler, const ResultStore& results, int count) {
  const Study& st = sampler.study();
  const auto metric = MetricTable()[st.worst_metric].value;
  // (class, key, index): class 0 diverged (key = divergence time, ascending), 1 failed, 2 succeeded
  // (key = −metric, so that ascending order puts the largest first); one small key per sample
  using Key = std::tuple<int, double, long long>;
  std::vector<Key> keys;
  results.ForEach([&](long long i, const InstanceResult& r) {
    keys.push_back(r.diverged() ? Key{0, r.diverged_at, i}
                                : Key{Succeeded(r, st.success) ? 2 : 1, -(r.metrics.*metric), i});
  });
  const size_t k = std::min(keys.size(), static_cast<size_t>(std::max(count, 0)));
  std::partial_sort(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(k), keys.end());
  std::vector<long long> out;
  for (size_t j = 0; j < k; ++j) out.push_back(std::get<2>(keys[j]));
  return out;
}

Summary Summarize(const Sampler& sampler, const ResultStore& results) {
  const Study& st = sampler.study();
  const auto& cols = sampler.columns();
  Summary s;
  s.samples = results.size();
  // pass 1: counts, divergence times, the failure indicator, and every sample's draws, one vector per
  // column: drawn once from (seed, index), a pure function, so one pass serves every row below
  std::vector<double> div_times, failure;
  std::vector<std::vector<double>> draws(cols.size());
  results.ForEach([&](long long i, const InstanceResult& r) {
    const std::vector<double> d = sampler.Draw(static_cast<std::uint64_t>(i));
    for (size_t c = 0; c < cols.size(); ++c) draws[c].push_back(d[c]);
    const bool ok = Succeeded(r, st.success);
    s.succeeded += ok;
    failure.push_back(ok ? 0.0 : 1.0);
    if (r.diverged()) {
      ++s.diverged;
      ++s.causes[static_cast<int>(r.cause)];
      div_times.push_back(r.diverged_at);
      return;
    }
    ++s.completed;
    s.position_settled += r.metrics.position_settled;
    s.attitude_settled += r.metrics.attitude_settled;
  });
  s.divergence_time = Describe(std::move(div_times));
  s.sensitivity.assign(kMetricCount + 1, std::vector<std::optional<double>>(cols.size()));
  for (size_t c = 0; c < cols.size(); ++c) {
    s.sensitivity[kMetricCount][c] = SpearmanCorrelation(draws[c], failure);
  }
  failure = {};
  // one metric column at a time, over the completed samples that have a value of it (SPEC §6: a
  // settling time only where that error settled)
  for (int m = 0; m < kMetricCount; ++m) {
    std::vector<double> values;
    std::vector<size_t> kept;  // the samples that have a value
    results.ForEach([&](long long i, const InstanceResult& r) {
      const auto v = r.diverged() ? std::nullopt : MetricValue(r.metrics, m);
      if (!v) return;
      values.push_back(*v);
      kept.push_back(static_cast<size_t>(i));
    });
    for (size_t c = 0; c < cols.size(); ++c) {
      std::vector<double> x;
      for (size_t i : kept) x.push_back(draws[c][i]);
      s.sensitivity[m][c] = SpearmanCorrelation(x, values);
    }
    s.metrics[m] = Describe(std::move(values));
  }
  s.worst = Worst(sampler, results, st.worst_count);
  return s;
}

nlohmann::json SampleJson(const Sampler& sampler, long long index, const InstanceResult& r,
                          const std::string& replay_prefix) {
  const std::vector<double> d = sampler.Draw(static_cast<std::uint64_t>(index));
  nlohmann::json draws = nlohmann::json::object();
  for (size_t c = 0; c < d.size(); ++c) draws[sampler.columns()[c].name] = d[c];
  const Instance in = sampler.MakeInstance(static_cast<std::uint64_t>(index));
  const std::string i = std::to_string(index);
  nlohmann::json j = ResultRecordJson(
      r, sampler.nominal().simulation,
      {replay_prefix + " --replay " + i + " --out replay-" + i, sampler.study().seed, index});
  j["index"] = index;
  j["success"] = Succeeded(r, sampler.study().success);
  j["draws"] = draws;
  j["truth_plant"] = PlantJson(in.plant);
  return j;
}

namespace {

/// The "study" object: the study as run (parameter columns with their distributions, truth
/// plant, disturbances with the noise seed, success criteria).
nlohmann::json StudyJson(const Sampler& sampler, long long samples) {
  const Study& st = sampler.study();
  const auto& cols = sampler.columns();
  nlohmann::json params = nlohmann::json::array();
  for (const ParameterColumn& c : cols) {
    const UncertainParameter& u = st.uncertain[c.parameter];
    nlohmann::json p = {{"name", c.name},
                        {"field", InfoOf(c.field).key},
                        {"axis", c.axis},
                        {"kind", c.relative ? "relative" : "absolute"},
                        {"distribution", kDistributionNames[static_cast<int>(u.distribution)]},
                        {"spread", c.spread},
                        {"nominal", c.nominal},
                        {"unit", c.unit()}};
    if (u.distribution == Distribution::kNormal) p["truncate"] = u.truncate;
    params.push_back(p);
  }
  // the file's flat success mapping (its field list), with the bounds that are given grouped under
  // "bounds"
  nlohmann::json success = ToJson(st.success, [](JsonWriter& w, const auto& x) { VisitSuccess(w, x); });
  nlohmann::json bounds = nlohmann::json::object();
  for (const MetricDef& m : MetricTable()) {
    if (!success[m.name].is_null()) bounds[m.name] = success[m.name];
    success.erase(m.name);
  }
  success["bounds"] = bounds;
  DisturbanceParams dist = st.disturbances;
  dist.seed = static_cast<double>(NoiseSeed(st.seed));
  return {{"name", st.name},
          {"file", st.file},
          {"seed", st.seed},
          {"noise_seed", NoiseSeed(st.seed)},
          {"samples", samples},
          {"controller_model", kControllerModelNames[static_cast<int>(st.controller_model)]},
          {"parameters", params},
          {"truth_plant", PlantJson(st.plant)},
          {"disturbances", ToJson(dist, [](JsonWriter& w, const auto& x) { VisitDisturbances(w, x); })},
          {"success", success},
          {"settling", ToJson(st.settling, [](JsonWriter& w, const auto& x) { VisitSettling(w, x); })},
          {"worst_metric", MetricTable()[st.worst_metric].name}};
}

/// The "sensitivity" object: Spearman ρ of every metric (and of failure) against every draw
/// column, with the three largest |ρ| of each row.
nlohmann::json SensitivityJson(const std::vector<ParameterColumn>& cols, const Summary& s) {
  nlohmann::json sens;
  sens["method"] = "spearman";
  sens["parameters"] = nlohmann::json::array();
  for (const ParameterColumn& c : cols) sens["parameters"].push_back(c.name);
  // under independence ρ is about N(0, 1/(n − 1)): |ρ| above ~3 of these is not noise
  sens["null_sd_completed"] = s.completed > 1 ? 1.0 / std::sqrt(s.completed - 1.0) : 0.0;
  sens["null_sd_all"] = s.samples > 1 ? 1.0 / std::sqrt(s.samples - 1.0) : 0.0;
  nlohmann::json matrix = nlohmann::json::object(), top = nlohmann::json::object();
  sens["metrics"] = nlohmann::json::array();  // the rows, in MetricTable order, then "failure"
  for (int m = 0; m <= kMetricCount; ++m) {
    const std::string name = m < kMetricCount ? MetricTable()[m].name : "failure";
    sens["metrics"].push_back(name);
    nlohmann::json row = nlohmann::json::object();
    for (size_t c = 0; c < cols.size(); ++c) row[cols[c].name] = OrNull(s.sensitivity[m][c]);
    matrix[name] = row;
    top[name] = TopOfRow(s.sensitivity[m], cols, 3);
  }
  sens["rho"] = matrix;
  sens["top"] = top;
  return sens;
}

}  // namespace

nlohmann::json ReportJson(const Sampler& sampler, const ResultStore& results,
                          const Summary& s, const std::string& replay_prefix) {
  const auto& cols = sampler.columns();
  nlohmann::json j;
  j["format"] = "ftquad-montecarlo-report/2";
  j["study"] = StudyJson(sampler, s.samples);
  j["scenario"] = ScenarioToJson(sampler.nominal());

  j["counts"] = {{"samples", s.samples},
                 {"completed", s.completed},
                 {"diverged", s.diverged},
                 {"succeeded", s.succeeded},
                 {"failed", s.samples - s.succeeded}};
  j["success_rate"] = s.samples > 0 ? static_cast<double>(s.succeeded) / s.samples : 0.0;
  const auto [lo, hi] = WilsonInterval(s.succeeded, s.samples);
  j["success_rate_wilson95"] = {lo, hi};
  nlohmann::json causes = nlohmann::json::object();
  for (int c = 1; c < kCauseCount; ++c) {
    causes[CauseName(static_cast<DivergenceCause>(c))] = s.causes[c];
  }
  j["divergence_causes"] = causes;
  j["divergence_time"] = StatsToJson(s.divergence_time);
  j["settled"] = {{"position", s.position_settled}, {"attitude", s.attitude_settled}};

  nlohmann::json metrics = nlohmann::json::object();
  for (int m = 0; m < kMetricCount; ++m) {
    nlohmann::json q = StatsToJson(s.metrics[m]);
    q["unit"] = MetricTable()[m].unit;
    metrics[MetricTable()[m].name] = q;
  }
  j["metrics"] = metrics;

  j["sensitivity"] = SensitivityJson(cols, s);

  nlohmann::json worst = nlohmann::json::array();
  for (long long i : s.worst) worst.push_back(SampleJson(sampler, i, results.At(i), replay_prefix));
  j["worst"] = worst;
  return j;
}

std::vector<std::string> SamplesCsvHeader(const Sampler& sampler) {
  std::vector<std::string> h{"index", "status", "success", "cause", "diverged_at"};
  for (const ParameterColumn& c : sampler.columns()) h.push_back(c.name);
  for (const MetricDef& m : MetricTable()) h.push_back(m.name);
  h.push_back("position_settled");
  h.push_back("attitude_settled");
  return h;
}

std::vector<CsvCell> SamplesCsvRow(const Sampler& sampler, long long index, const InstanceResult& r) {
  std::vector<CsvCell> cells{CsvCell::Whole(index), CsvCell::Text(r.diverged() ? "diverged" : "ok"),
                             CsvCell::Whole(Succeeded(r, sampler.study().success) ? 1 : 0),
                             CsvCell::Text(CauseName(r.cause)),
                             CsvCell::Number(r.diverged() ? r.diverged_at : 0.0)};
  for (double d : sampler.Draw(static_cast<std::uint64_t>(index))) cells.push_back(CsvCell::Number(d));
  for (int m = 0; m < kMetricCount; ++m) cells.push_back(CsvCell::Maybe(MetricValue(r.metrics, m)));
  cells.push_back(CsvCell::Number(r.metrics.position_settled ? 1.0 : 0.0));
  cells.push_back(CsvCell::Number(r.metrics.attitude_settled ? 1.0 : 0.0));
  return cells;
}

std::vector<std::string> SamplesCsvCells(const Sampler& sampler, long long index,
                                         const InstanceResult& r) {
  return CellTexts(SamplesCsvRow(sampler, index, r));
}

std::string ReplayPrefix(const std::string& scenario_file, const std::string& study_file,
                         std::uint64_t seed, const std::vector<std::string>& overrides) {
  std::string s = "ftquad montecarlo";
  if (!scenario_file.empty()) s += " --scenario " + ShellWord(scenario_file);
  s += " --study " + ShellWord(study_file) + " --seed " + std::to_string(seed);
  for (const std::string& o : overrides) s += " --set " + ShellWord(o);
  return s;
}

}  // namespace ftq::robustness
