// The Monte-Carlo engine (ftq/monte_carlo.h): any sample rebuilt alone equals its place in a run,
// bit for bit; ranges, chunks and threads do not change a byte; the sink sees every sample exactly
// once, in index order, as chunks complete (the engine keeps no per-sample buffer).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "ftq/monte_carlo.h"
#include "ftq/result_record.h"

namespace ftq {
namespace {

/// A short flight with every family of perturbation declared: a Sobol-free uniform initial box,
/// uniform and normal parameters, gusts and sensor noise.
MonteCarloModel Model() {
  MonteCarloModel m;
  m.nominal.simulation.t_end = 0.3;
  m.nominal.simulation.dt = 0.002;
  m.seed = 11;
  m.initial = InitialStateSampling{};
  m.initial->position = {0.5, 0.5, 0.2};
  UncertainParameter mass;
  mass.field = UncertainField::kMass;
  mass.spread = {0.2, 0, 0};
  UncertainParameter inertia;
  inertia.field = UncertainField::kInertia;
  inertia.distribution = Distribution::kNormal;
  inertia.spread = {0.1, 0.1, 0.05};
  inertia.truncate = 2.0;
  m.parameters = {mass, inertia};
  DisturbanceParams d;
  d.gust_sigma = {0.05, 0.05, 0.02};
  d.noise_position = {0.002, 0.002, 0.002};
  d.seed = static_cast<double>(NoiseSeed(m.seed));
  m.disturbances = d;
  m.chunk = 7;
  return m;
}

struct Collected {
  std::vector<SampleDraw> draws;
  std::vector<InstanceResult> results;
};

Collected Fly(const MonteCarloModel& m, long long begin, long long end, int threads = 1) {
  Collected c;
  EngineOptions o;
  o.threads = threads;
  RunMonteCarlo(m, begin, end, o, [&](const SampleDraw& d, const InstanceResult& r) {
    c.draws.push_back(d);
    c.results.push_back(r);
  });
  return c;
}

void ExpectSameBits(const InstanceResult& a, const InstanceResult& b, long long i) {
  EXPECT_EQ(a.status, b.status) << i;
  EXPECT_EQ(std::memcmp(&a.metrics, &b.metrics, sizeof(Metrics)), 0) << i;
  EXPECT_EQ(std::memcmp(a.final_state.data(), b.final_state.data(), sizeof(a.final_state)), 0) << i;
}

TEST(MonteCarloEngine, AnySampleRebuiltAloneIsBitIdentical) {
  const MonteCarloModel m = Model();
  const Collected all = Fly(m, 0, 20, 2);
  ASSERT_EQ(all.results.size(), 20u);
  for (long long i : {0LL, 6LL, 7LL, 13LL, 19LL}) {
    // the draw from (seed, i) alone ...
    const SampleDraw d = DrawSample(m, static_cast<std::uint64_t>(i));
    EXPECT_EQ(d.offsets, all.draws[i].offsets) << i;
    EXPECT_EQ(d.deltas, all.draws[i].deltas) << i;
    // ... flown alone, on the reference path too
    const BatchResult one = SimulateBatch(SampleBatch(m, {d}), BatchOptions{1});
    ExpectSameBits(one.instances[0], all.results[i], i);
    const Instance in = SampleInstance(m, d);
    EXPECT_EQ(in.noise_stream, static_cast<std::uint64_t>(i));
    const InstanceResult ref =
        SimulateReference(in, m.nominal.trajectory, m.nominal.simulation, nullptr, m.settling);
    EXPECT_EQ(ref.status, all.results[i].status) << i;
    EXPECT_NEAR(ref.metrics.max_position, all.results[i].metrics.max_position, 1e-9) << i;
  }
}

TEST(MonteCarloEngine, RangesChunksAndThreadsDoNotChangeAByte) {
  MonteCarloModel m = Model();
  const Collected whole = Fly(m, 0, 23, 1);
  Collected split = Fly(m, 0, 9, 2);
  const Collected rest = Fly(m, 9, 23, 2);
  split.results.insert(split.results.end(), rest.results.begin(), rest.results.end());
  m.chunk = 1000;
  const Collected one_chunk = Fly(m, 0, 23, 2);
  ASSERT_EQ(split.results.size(), whole.results.size());
  for (size_t i = 0; i < whole.results.size(); ++i) {
    ExpectSameBits(split.results[i], whole.results[i], static_cast<long long>(i));
    ExpectSameBits(one_chunk.results[i], whole.results[i], static_cast<long long>(i));
  }
}

TEST(MonteCarloEngine, SinkSeesEverySampleOnceInOrderAsChunksComplete) {
  const MonteCarloModel m = Model();  // chunk 7
  std::vector<long long> seen, progress_at_sink;
  long long progress = 0;
  EngineOptions o;
  o.threads = 1;
  o.progress = [&](long long done) { progress = done; };
  const long long done = RunMonteCarlo(m, 3, 40, o, [&](const SampleDraw& d, const InstanceResult&) {
    seen.push_back(static_cast<long long>(d.index));
    progress_at_sink.push_back(progress);
  });
  EXPECT_EQ(done, 40);
  ASSERT_EQ(seen.size(), 37u);
  for (size_t k = 0; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k], 3 + static_cast<long long>(k));
    // sample k is sunk before the progress of its own chunk is reported: nothing waits for the end
    EXPECT_EQ(progress_at_sink[k], static_cast<long long>(k / 7) * 7);
  }
  EXPECT_EQ(progress, 37);
}

TEST(MonteCarloEngine, DrawsFollowTheDeclaredOrderAndStreams) {
  MonteCarloModel m = Model();
  const SampleDraw d = DrawSample(m, 5);
  // initial offsets first (12 draws of Rng(seed, 5)), then the parameters from the same generator
  Rng rng(m.seed, 5);
  const OffsetVector offsets = DrawOffsets(*m.initial, m.seed, 5, rng);
  std::vector<double> deltas(4);
  DrawParameters(m.parameters, rng, deltas.data());
  EXPECT_EQ(d.offsets, offsets);
  EXPECT_EQ(d.deltas, deltas);
  EXPECT_LE(std::fabs(d.deltas[0]), 0.2);
  EXPECT_LE(std::fabs(d.deltas[1]), 0.2);  // 2σ truncation
  // without an initial-state model the parameters come first
  m.initial.reset();
  Rng fresh(m.seed, 5);
  DrawParameters(m.parameters, fresh, deltas.data());
  EXPECT_EQ(DrawSample(m, 5).deltas, deltas);
  const Instance in = SampleInstance(m, DrawSample(m, 5));
  EXPECT_EQ(in.initial.position, m.nominal.initial.position);
  ASSERT_TRUE(in.controller_model.has_value());  // nominal controller model by default
  EXPECT_EQ(in.controller_model->mass, m.nominal.plant.mass);
  EXPECT_EQ(in.plant.mass, m.nominal.plant.mass * (1.0 + deltas[0]));
}

// One result record for every output: status, diverged_at, cause code and sentence, metrics with
// null settling times where nothing settled (SPEC §6), replay.
TEST(ResultRecord, OneShapeForOkAndDivergedRuns) {
  InstanceResult ok;
  ok.metrics.position_settled = false;
  ok.metrics.settling_time_position = 3.0;
  ok.metrics.attitude_settled = true;
  ok.metrics.settling_time_attitude = 1.5;
  const nlohmann::json a = ResultRecordJson(ok, SimOptions{}, {"ftquad simulate --out DIR", {}, {}});
  EXPECT_EQ(a["status"], "ok");
  EXPECT_TRUE(a["diverged_at"].is_null());
  EXPECT_TRUE(a["cause"].is_null());
  EXPECT_TRUE(a["cause_text"].is_null());
  EXPECT_TRUE(a["metrics"]["settling_time_position"].is_null());
  EXPECT_EQ(a["metrics"]["settling_time_attitude"], 1.5);
  EXPECT_EQ(a["replay"]["command"], "ftquad simulate --out DIR");
  EXPECT_TRUE(a["replay"]["seed"].is_null());
  InstanceResult div;
  div.status = Status::kDiverged;
  div.diverged_at = 2.5;
  div.cause = DivergenceCause::kAttitudeLimit;
  div.cause_value = 89.5;
  div.metrics.position_settled = div.metrics.attitude_settled = false;
  const nlohmann::json b = ResultRecordJson(div, SimOptions{}, {"x", 7, 3});
  EXPECT_EQ(b["status"], "diverged");
  EXPECT_EQ(b["diverged_at"], 2.5);
  EXPECT_EQ(b["cause"], "attitude_limit");
  EXPECT_EQ(b["cause_text"], DescribeCause(div, SimOptions{}));
  EXPECT_EQ(b["replay"]["seed"], 7);
  EXPECT_EQ(b["replay"]["index"], 3);
  std::vector<std::string> ka, kb;
  for (const auto& [k, v] : a.items()) ka.push_back(k);
  for (const auto& [k, v] : b.items()) kb.push_back(k);
  EXPECT_EQ(ka, kb);
}

}  // namespace
}  // namespace ftq
