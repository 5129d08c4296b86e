// Sampling: the perturbations are applied as specified (mean and spread of the drawn parameters over
// many samples), and every sample is a pure function of (seed, index).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ftq/verify/sampler.h"
#include "ftq/statistics.h"
#include "ftq/scenario_io.h"

namespace ftq::robustness {
namespace {

constexpr int kDraws = 20000;
// Standard error of a sample mean of kDraws values is sd/sqrt(kDraws) ≈ 0.7 % of sd; five of them.
constexpr double kMeanTol = 5.0 / 141.42;        ///< in units of the expected sd
// The sample sd of kDraws values has relative standard error ≲ 0.5 % (uniform and normal); 3 %
// leaves room for five of them while still catching a wrong factor such as 1/√3 vs 1/2 (13 %).
constexpr double kSdRelTol = 0.03;

struct Moments {
  double mean = 0, sd = 0, min = 1e300, max = -1e300;
};

Moments MomentsOf(const std::vector<double>& x) {
  Moments m;
  for (double v : x) {
    m.mean += v;
    m.min = std::min(m.min, v);
    m.max = std::max(m.max, v);
  }
  m.mean /= x.size();
  for (double v : x) m.sd += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(m.sd / (x.size() - 1));
  return m;
}

Sampler SamplerFor(const std::string& text, std::uint64_t seed = 1) {
  Study st = ParseStudy(text, "test.yaml", DefaultScenario());
  st.seed = seed;
  return Sampler(DefaultScenario(), st);
}

/// sd of N(0, 1) truncated to [−c, c]: sqrt(1 − 2 c φ(c) / (2Φ(c) − 1)).
double TruncatedNormalSd(double c) {
  const double phi = std::exp(-0.5 * c * c) / std::sqrt(2 * M_PI);
  const double mass = std::erf(c / std::sqrt(2.0));
  return std::sqrt(1.0 - 2.0 * c * phi / mass);
}

TEST(StudySampler, UniformRelativeMassHasTheSpecifiedMeanAndSpread) {
  const Sampler s = SamplerFor("uncertain:\n  mass: {distribution: uniform, relative: 0.2}\n");
  const double m0 = DefaultScenario().plant.mass;
  std::vector<double> mass;
  for (int i = 0; i < kDraws; ++i) mass.push_back(s.MakeInstance(i).plant.mass);
  const Moments m = MomentsOf(mass);
  const double sd = 0.2 * m0 / std::sqrt(3.0);  // U[−a, a] has sd a/√3
  EXPECT_NEAR(m.mean, m0, kMeanTol * sd);
  EXPECT_NEAR(m.sd, sd, kSdRelTol * sd);
  EXPECT_GE(m.min, 0.8 * m0);
  EXPECT_LT(m.max, 1.2 * m0);
  EXPECT_LT(m.min, 0.81 * m0);  // the whole range is used
  EXPECT_GT(m.max, 1.19 * m0);
}

TEST(StudySampler, TruncatedNormalInertiaPerAxisHasTheSpecifiedSpreads) {
  const Sampler s = SamplerFor(
      "uncertain:\n  inertia: {distribution: normal, relative: [0.1, 0.05, 0.0], truncate: 2}\n");
  const Vec3 j0 = DefaultScenario().plant.inertia;
  std::vector<double> jx, jy, jz;
  for (int i = 0; i < kDraws; ++i) {
    const PlantParams p = s.MakeInstance(i).plant;
    jx.push_back(p.inertia[0]);
    jy.push_back(p.inertia[1]);
    jz.push_back(p.inertia[2]);
  }
  const double c = TruncatedNormalSd(2.0);  // ≈ 0.880
  const Moments mx = MomentsOf(jx), my = MomentsOf(jy), mz = MomentsOf(jz);
  EXPECT_NEAR(mx.mean, j0[0], kMeanTol * 0.1 * c * j0[0]);
  EXPECT_NEAR(mx.sd, 0.1 * c * j0[0], kSdRelTol * 0.1 * c * j0[0]);
  EXPECT_NEAR(my.sd, 0.05 * c * j0[1], kSdRelTol * 0.05 * c * j0[1]);
  EXPECT_GE(mx.min, j0[0] * (1 - 0.2));  // truncation at 2σ holds
  EXPECT_LE(mx.max, j0[0] * (1 + 0.2));
  EXPECT_EQ(mz.min, j0[2]);  // a zero spread leaves the axis exactly nominal
  EXPECT_EQ(mz.max, j0[2]);
  // axes are independent draws: |ρ| of independent samples is ~ 1/sqrt(n) = 0.007
  EXPECT_LT(std::fabs(*SpearmanCorrelation(jx, jy)), 0.04);
}

TEST(StudySampler, AbsoluteWindIsAnOffsetAroundTheNominal) {
  const Sampler s = SamplerFor(
      "plant:\n  wind_force: [0.5, 0, 0]\n"
      "uncertain:\n  wind_force: {distribution: normal, absolute: [0.3, 0.1, 0]}\n");
  std::vector<double> wx, wy;
  for (int i = 0; i < kDraws; ++i) {
    const PlantParams p = s.MakeInstance(i).plant;
    wx.push_back(p.wind_force[0]);
    wy.push_back(p.wind_force[1]);
    EXPECT_EQ(p.wind_force[2], 0.0);
  }
  const double c = TruncatedNormalSd(3.0);  // default truncation 3σ: ≈ 0.986
  const Moments mx = MomentsOf(wx), my = MomentsOf(wy);
  EXPECT_NEAR(mx.mean, 0.5, kMeanTol * 0.3 * c);
  EXPECT_NEAR(mx.sd, 0.3 * c, kSdRelTol * 0.3 * c);
  EXPECT_NEAR(my.mean, 0.0, kMeanTol * 0.1 * c);
  EXPECT_NEAR(my.sd, 0.1 * c, kSdRelTol * 0.1 * c);
}

TEST(StudySampler, CommonDrawScalesEveryAxisAlike) {
  const Sampler s = SamplerFor("uncertain:\n  inertia: {relative: 0.3, per_axis: false}\n");
  ASSERT_EQ(s.columns().size(), 1u);
  const Vec3 j0 = DefaultScenario().plant.inertia;
  for (int i = 0; i < 50; ++i) {
    const PlantParams p = s.MakeInstance(i).plant;
    const double d = s.Draw(i)[0];
    for (int a = 0; a < 3; ++a) EXPECT_EQ(p.inertia[a], j0[a] * (1 + d));
  }
}

TEST(StudySampler, SampleIsAPureFunctionOfSeedAndIndex) {
  const std::string text =
      "uncertain:\n  mass: {relative: 0.2}\n  drag_coefficient: {distribution: normal, relative: 0.3}\n";
  const Sampler a = SamplerFor(text, 42), b = SamplerFor(text, 42), other = SamplerFor(text, 43);
  // draw out of order on one sampler, in order on the other
  for (std::uint64_t i : {17u, 3u, 999u, 0u}) EXPECT_EQ(a.Draw(i), b.Draw(i));
  EXPECT_NE(a.Draw(5), a.Draw(6));
  EXPECT_NE(a.Draw(5), other.Draw(5));
}

TEST(StudySampler, InstanceCarriesTheNominalControllerModelAndItsNoiseStream) {
  Study st = ParseStudy("uncertain:\n  mass: {relative: 0.2}\ndisturbances:\n  gust_sigma: 0.1\n",
                        "t.yaml", DefaultScenario());
  st.seed = 9;
  const Sampler s(DefaultScenario(), st);
  const Instance in = s.MakeInstance(12);
  ASSERT_TRUE(in.controller_model.has_value());
  EXPECT_EQ(in.controller_model->mass, DefaultScenario().plant.mass);
  EXPECT_NE(in.plant.mass, DefaultScenario().plant.mass);
  EXPECT_EQ(in.noise_stream, 12u);
  EXPECT_EQ(in.disturbances.seed, static_cast<double>(NoiseSeed(9)));
  EXPECT_EQ(in.disturbances.gust_sigma[1], 0.1);

  st.controller_model = ControllerModel::kTruth;
  const Instance truth = Sampler(DefaultScenario(), st).MakeInstance(12);
  EXPECT_FALSE(truth.controller_model.has_value());  // the controller sees the perturbed plant
  EXPECT_EQ(truth.plant.mass, in.plant.mass);
}

TEST(StudySampler, ProblemCoversTheRangeWithTheStudySettling) {
  Study st = ParseStudy("settling: {position: 0.2}\nuncertain:\n  mass: {relative: 0.2}\n", "t.yaml",
                        DefaultScenario());
  const Sampler s(DefaultScenario(), st);
  const BatchProblem pb = s.MakeProblem(10, 14);
  ASSERT_EQ(pb.instances.size(), 4u);
  EXPECT_EQ(pb.instances[0].noise_stream, 10u);
  EXPECT_EQ(pb.instances[3].plant.mass, s.MakeInstance(13).plant.mass);
  EXPECT_EQ(pb.settling.position, 0.2);
  EXPECT_NO_THROW(pb.Validate());
}

}  // namespace
}  // namespace ftq::robustness
