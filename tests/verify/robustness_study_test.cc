// Running studies: zero perturbation reproduces the nominal run bit for bit, a sample replays from
// (seed, index) alone, results do not depend on chunks, shards or threads, and the reduction to
// report.json counts, ranks and orders what it should.
#include <gtest/gtest.h>

#include <algorithm>

#include "ftq/verify/robustness_study.h"
#include "ftq/scenario_io.h"

namespace ftq::robustness {
namespace {

/// The paper flight cut to a short horizon: long enough for the first climb and the controller's
/// transients, short enough for a test (a 3 s flight costs ~20–50 ms of one core).
Scenario ShortPaperFlight(double t_end = 3.0) {
  Scenario s = DefaultScenario();
  s.simulation.t_end = t_end;
  return s;
}

/// Every field of two results, bit for bit (EXPECT_EQ on doubles is exact equality).
void ExpectIdentical(const InstanceResult& a, const InstanceResult& b, const std::string& what) {
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.cause, b.cause) << what;
  EXPECT_EQ(a.diverged_at, b.diverged_at) << what;
  EXPECT_EQ(a.cause_value, b.cause_value) << what;
  for (const MetricDef& m : MetricTable()) {
    EXPECT_EQ(a.metrics.*m.value, b.metrics.*m.value) << what << ": " << m.name;
  }
  EXPECT_EQ(a.metrics.duration, b.metrics.duration) << what;
  EXPECT_EQ(a.metrics.position_settled, b.metrics.position_settled) << what;
  EXPECT_EQ(a.metrics.attitude_settled, b.metrics.attitude_settled) << what;
  EXPECT_EQ(a.final_state, b.final_state) << what;
}

const char* const kZeroStudy = R"(
uncertain:
  mass: {distribution: uniform, relative: 0}
  inertia: {distribution: normal, relative: 0}
  thrust_coefficient: {relative: 0}
  torque_coefficient: {relative: 0}
  drag_coefficient: {distribution: normal, relative: 0}
  wind_force: {absolute: 0}
  body_torque: {distribution: normal, absolute: 0}
)";

const char* const kRichStudy = R"(
chunk_size: 5
uncertain:
  mass: {distribution: uniform, relative: 0.25}
  inertia: {distribution: normal, relative: 0.15}
  drag_coefficient: {relative: 0.5}
  wind_force: {distribution: normal, absolute: [0.3, 0.3, 0.1]}
disturbances:
  gust_sigma: [0.2, 0.2, 0.1]
  gust_time_constant: 0.5
  torque_sigma: 0.002
  noise_position: 0.005
  noise_attitude: 0.002
)";

Sampler SamplerFor(const std::string& text, const Scenario& scenario, std::uint64_t seed = 3) {
  Study st = ParseStudy(text, "test.yaml", scenario);
  st.seed = seed;
  return Sampler(scenario, st);
}

TEST(StudyRun, ZeroPerturbationReproducesTheNominalRunBitForBit) {
  const Scenario nominal = ShortPaperFlight();
  const Sampler s = SamplerFor(kZeroStudy, nominal);
  const std::vector<InstanceResult> samples = RunSamples(s, 0, 6);
  BatchProblem pb = ProblemFromScenario(nominal, /*record=*/false);
  pb.settling = s.study().settling;
  const InstanceResult reference = SimulateBatch(pb).instances[0];
  ASSERT_FALSE(reference.diverged());
  ASSERT_GT(reference.metrics.max_position, 0.0);
  for (size_t i = 0; i < samples.size(); ++i) {
    ExpectIdentical(samples[i], reference, "sample " + std::to_string(i));
  }
}

TEST(StudyRun, PerturbationsAndDisturbancesReachTheSimulation) {
  // the guard on the test above: the same machinery with non-zero spreads changes the run
  const Scenario nominal = ShortPaperFlight();
  const InstanceResult zero = RunSamples(SamplerFor(kZeroStudy, nominal), 0, 1)[0];
  const InstanceResult mass_only =
      RunSamples(SamplerFor("uncertain:\n  mass: {relative: 0.2}\n", nominal), 0, 1)[0];
  const InstanceResult gust_only =
      RunSamples(SamplerFor("disturbances:\n  gust_sigma: 0.3\n", nominal), 0, 1)[0];
  EXPECT_NE(zero.metrics.ise_position, mass_only.metrics.ise_position);
  EXPECT_NE(zero.metrics.ise_position, gust_only.metrics.ise_position);
  // the controller's model: knowing the true mass changes the run too
  Study st = ParseStudy("controller_model: truth\nuncertain:\n  mass: {relative: 0.2}\n", "t.yaml",
                        nominal);
  st.seed = 3;
  const InstanceResult known = RunSamples(Sampler(nominal, st), 0, 1)[0];
  EXPECT_NE(known.metrics.ise_position, mass_only.metrics.ise_position);
}

TEST(StudyRun, SampleReplaysFromSeedAndIndexAlone) {
  const Scenario nominal = ShortPaperFlight();
  const std::vector<InstanceResult> all = RunSamples(SamplerFor(kRichStudy, nominal), 0, 12);
  for (long long i : {0LL, 7LL, 11LL}) {
    const Sampler fresh = SamplerFor(kRichStudy, nominal);  // nothing shared with the study run
    const BatchResult alone = SimulateBatch(fresh.MakeProblem(i, i + 1));
    ExpectIdentical(alone.instances[0], all[i], "replay of sample " + std::to_string(i));
  }
  EXPECT_NE(all[3].metrics.ise_position, all[4].metrics.ise_position);
}

TEST(StudyRun, ShardsChunksAndThreadsDoNotChangeAnyResult) {
  const Scenario nominal = ShortPaperFlight(2.0);
  Study st = ParseStudy(kRichStudy, "t.yaml", nominal);
  st.seed = 11;
  st.chunk_size = 1000;
  const Sampler whole(nominal, st);
  st.chunk_size = 3;
  const Sampler chunked(nominal, st);
  RunOptions one_thread;
  one_thread.threads = 1;
  const std::vector<InstanceResult> ref = RunSamples(whole, 0, 19, one_thread);
  // two "ranks" of unequal size (the second starts mid-block of 8 lanes), two threads each
  RunOptions two;
  two.threads = 2;
  std::vector<InstanceResult> sharded = RunSamples(chunked, 0, 10, two);
  const std::vector<InstanceResult> rest = RunSamples(chunked, 10, 19, two);
  sharded.insert(sharded.end(), rest.begin(), rest.end());
  ASSERT_EQ(sharded.size(), ref.size());
  for (size_t i = 0; i < ref.size(); ++i) ExpectIdentical(sharded[i], ref[i], "sample " + std::to_string(i));
}

TEST(StudyRun, ProgressReportsEveryChunk) {
  const Sampler s = SamplerFor("chunk_size: 2\nuncertain:\n  mass: {relative: 0.1}\n",
                               ShortPaperFlight(0.5));
  std::vector<long long> seen;
  RunOptions o;
  o.progress = [&](long long done) { seen.push_back(done); };
  EXPECT_EQ(RunSamples(s, 4, 9, o).size(), 5u);
  EXPECT_EQ(seen, (std::vector<long long>{2, 4, 5}));
}

// ---- reduction, on hand-made results (no simulation) -----------------------------------------

InstanceResult Completed(double max_position, double rms_position) {
  InstanceResult r;
  r.metrics.max_position = max_position;
  r.metrics.rms_position = rms_position;
  return r;
}

InstanceResult Diverged(double at, DivergenceCause cause) {
  InstanceResult r;
  r.status = Status::kDiverged;
  r.diverged_at = at;
  r.cause = cause;
  return r;
}

TEST(StudyReport, CountsOrdersAndRanks) {
  const Scenario nominal = ShortPaperFlight();
  const Sampler s = SamplerFor(
      "success:\n  max_position_error: 1.0\nworst: {count: 4}\n"
      "uncertain:\n  mass: {relative: 0.2}\n  drag_coefficient: {relative: 0}\n",
      nominal);
  const int n = 40;
  std::vector<InstanceResult> results;
  for (int i = 0; i < n; ++i) {
    const double d_mass = s.Draw(i)[0];
    // a metric that grows with the mass draw, and fails its bound for the heaviest draws
    results.push_back(Completed(1.0 + 5.0 * d_mass, 0.1));
  }
  results[5] = Diverged(2.5, DivergenceCause::kAttitudeLimit);
  results[9] = Diverged(1.0, DivergenceCause::kPositionError);
  results[20] = Diverged(2.5, DivergenceCause::kAttitudeLimit);

  const Summary sum = Summarize(s, VectorRecords<InstanceResult>(results));
  EXPECT_EQ(sum.samples, n);
  EXPECT_EQ(sum.diverged, 3);
  EXPECT_EQ(sum.completed, n - 3);
  EXPECT_EQ(sum.causes[static_cast<int>(DivergenceCause::kAttitudeLimit)], 2);
  EXPECT_EQ(sum.causes[static_cast<int>(DivergenceCause::kPositionError)], 1);
  long long expect_ok = 0;
  for (const InstanceResult& r : results) expect_ok += !r.diverged() && r.metrics.max_position <= 1.0;
  EXPECT_EQ(sum.succeeded, expect_ok);
  EXPECT_GT(expect_ok, 5);
  EXPECT_LT(expect_ok, n - 5);
  EXPECT_EQ(sum.divergence_time.count, 3);
  EXPECT_EQ(sum.divergence_time.min, 1.0);
  const int mp = MetricIndex("max_position_error"), rms = MetricIndex("rms_position_error");
  EXPECT_EQ(sum.metrics[mp].count, n - 3);
  // the metric is a monotone function of the mass draw: ρ = 1; the zero-spread drag column and the
  // constant rms metric have no ρ
  EXPECT_NEAR(*sum.sensitivity[mp][0], 1.0, 1e-12);
  EXPECT_FALSE(sum.sensitivity[mp][1].has_value());
  EXPECT_FALSE(sum.sensitivity[rms][0].has_value());
  EXPECT_GT(*sum.sensitivity[kMetricCount][0], 0.5);  // failure goes with heavy draws
  // worst: diverged earliest first (index breaks the tie at 2.5 s), then the largest failing metric
  ASSERT_EQ(sum.worst.size(), 4u);
  EXPECT_EQ(sum.worst[0], 9);
  EXPECT_EQ(sum.worst[1], 5);
  EXPECT_EQ(sum.worst[2], 20);
  long long heaviest = -1;
  for (int i = 0; i < n; ++i) {
    if (results[i].diverged()) continue;
    if (heaviest < 0 || results[i].metrics.max_position > results[heaviest].metrics.max_position) heaviest = i;
  }
  EXPECT_EQ(sum.worst[3], heaviest);

  const nlohmann::json j = ReportJson(s, VectorRecords<InstanceResult>(results), sum, "ftquad montecarlo --study t.yaml --seed 3");
  EXPECT_EQ(j["counts"]["diverged"], 3);
  EXPECT_EQ(j["divergence_causes"]["attitude_limit"], 2);
  EXPECT_TRUE(j["sensitivity"]["rho"]["max_position_error"]["drag_coefficient"].is_null());
  EXPECT_EQ(j["sensitivity"]["top"]["max_position_error"][0]["parameter"], "mass");
  EXPECT_EQ(j["worst"][0]["index"], 9);
  EXPECT_EQ(j["worst"][0]["replay"]["command"],
            "ftquad montecarlo --study t.yaml --seed 3 --replay 9 --out replay-9");
  EXPECT_EQ(j["worst"][0]["replay"]["seed"], s.study().seed);
  EXPECT_EQ(j["worst"][0]["replay"]["index"], 9);
  EXPECT_EQ(j["worst"][0]["status"], "diverged");
  EXPECT_TRUE(j["worst"][0]["cause"].is_string());
  EXPECT_TRUE(j["worst"][0]["cause_text"].is_string());
  EXPECT_EQ(j["worst"][3]["truth_plant"]["mass"],
            nominal.plant.mass * (1 + s.Draw(heaviest)[0]));
  const double rate = j["success_rate"];
  EXPECT_EQ(rate, static_cast<double>(expect_ok) / n);
  EXPECT_LE(j["success_rate_wilson95"][0].get<double>(), rate);
  EXPECT_GE(j["success_rate_wilson95"][1].get<double>(), rate);
  EXPECT_EQ(j.dump().find("NaN"), std::string::npos);
}

TEST(StudyReport, SuccessCriteriaRequireSettlingWhenAsked) {
  SuccessCriteria c;
  InstanceResult r = Completed(0.5, 0.1);
  r.metrics.position_settled = false;
  EXPECT_TRUE(Succeeded(r, c));
  c.position_settled = true;
  EXPECT_FALSE(Succeeded(r, c));
  r.metrics.position_settled = true;
  EXPECT_TRUE(Succeeded(r, c));
  c.bounds[MetricIndex("rms_position_error")] = 0.05;
  EXPECT_FALSE(Succeeded(r, c));
  EXPECT_FALSE(Succeeded(Diverged(1.0, DivergenceCause::kNonFinite), SuccessCriteria{}));
}

// SPEC §6: a sample that did not settle has no settling time: left out of that metric's statistics
// and correlations, failing a bound on it, empty in the CSV row.
TEST(StudyReport, UnsettledSamplesHaveNoSettlingTime) {
  const Sampler s = SamplerFor("uncertain:\n  mass: {relative: 0.2}\n", ShortPaperFlight());
  std::vector<InstanceResult> results;
  for (int i = 0; i < 10; ++i) {
    InstanceResult r = Completed(0.5, 0.1);
    r.metrics.settling_time_position = 1.0 + 0.1 * s.Draw(i)[0];
    r.metrics.position_settled = i % 2 == 0;
    if (!r.metrics.position_settled) r.metrics.settling_time_position = 3.001;  // t_end + dt
    results.push_back(r);
  }
  const int k = MetricIndex("settling_time_position");
  const Summary sum = Summarize(s, VectorRecords<InstanceResult>(results));
  EXPECT_EQ(sum.metrics[k].count, 5);
  EXPECT_LT(sum.metrics[k].max, 1.1);  // never the 3.001 of an unsettled run
  EXPECT_NEAR(*sum.sensitivity[k][0], 1.0, 1e-12);  // over the five that settled
  SuccessCriteria c;
  c.bounds[k] = 10.0;
  EXPECT_FALSE(Succeeded(results[1], c));
  EXPECT_TRUE(Succeeded(results[0], c));
  const std::vector<std::string> h = SamplesCsvHeader(s);
  const auto at = std::find(h.begin(), h.end(), "settling_time_position") - h.begin();
  EXPECT_EQ(SamplesCsvRow(s, 1, results[1])[at].kind, CsvCell::Kind::kEmpty);
  EXPECT_EQ(SamplesCsvRow(s, 0, results[0])[at].kind, CsvCell::Kind::kNumber);
}

TEST(StudyReport, CsvRowsFollowTheHeader) {
  const Sampler s = SamplerFor("uncertain:\n  inertia: {relative: 0.1}\n", ShortPaperFlight());
  const std::vector<std::string> h = SamplesCsvHeader(s);
  const std::vector<CsvCell> row = SamplesCsvRow(s, 3, Completed(0.7, 0.2));
  ASSERT_EQ(h.size(), row.size());
  EXPECT_EQ(h[4], "diverged_at");
  EXPECT_EQ(h[5], "inertia_x");
  EXPECT_EQ(row[5].number, s.Draw(3)[0]);
  const auto col = [&](const std::string& name) { return std::find(h.begin(), h.end(), name) - h.begin(); };
  EXPECT_EQ(row[col("max_position_error")].number, 0.7);
  EXPECT_EQ(row[col("position_settled")].number, 1.0);
}

}  // namespace
}  // namespace ftq::robustness
