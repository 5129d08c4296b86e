#include <gtest/gtest.h>

#include <cmath>

#include "ftq/trajectory.h"

namespace ftq {
namespace {

TEST(Trajectory, PaperPiecesSwitchAtExactTimes) {
  TrajectorySpec s;
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(s, std::nextafter(20.0, 0.0)).v[2], 1.0);  // t < 20: climb
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(s, 20.0).v[2], 0.0);                        // t = 20: second piece
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(s, 20.0).p[2], 20.0);
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(s, 30.0).p[0], 10.0 + std::cos(30.0));
  // the documented jump at 30 s of about (3.08, 2.94, 0) m
  const Desired before = EvaluateTrajectory(s, std::nextafter(30.0, 0.0));
  const Desired after = EvaluateTrajectory(s, 30.0);
  EXPECT_NEAR(after.p[0] - before.p[0], 3.08, 0.01);
  EXPECT_NEAR(after.p[1] - before.p[1], 2.94, 0.01);
  // z continuous at 45 s and on the ground at 50 s
  EXPECT_NEAR(EvaluateTrajectory(s, std::nextafter(45.0, 0.0)).p[2], EvaluateTrajectory(s, 45.0).p[2], 1e-12);
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(s, 50.0).p[2], 0.0);
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(s, 60.0).v[2], 0.0);
  // Ẍ_d: zero on the straight pieces, the circle's centripetal term on the spiral
  EXPECT_EQ(EvaluateTrajectory(s, 10.0).a[0], 0.0);
  EXPECT_EQ(EvaluateTrajectory(s, 25.0).a[1], 0.0);
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(s, 33.0).a[0], -std::cos(33.0));
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(s, 33.0).a[1], -std::sin(33.0));
  EXPECT_EQ(EvaluateTrajectory(s, 47.0).a[2], 0.0);
}

TEST(Trajectory, VelocityIsTheDerivativeOfPositionInsideEveryPiece) {
  TrajectorySpec paper, helix, eight, point;
  helix.type = TrajectoryType::kHelix;
  helix.climb_rate = 0.3;
  helix.radius = 2.0;
  eight.type = TrajectoryType::kFigureEight;
  eight.angular_rate = 0.7;
  point.type = TrajectoryType::kSetpoint;
  point.position = {1, 2, 3};
  constexpr double kH = 1e-6;
  for (const TrajectorySpec* s : {&paper, &helix, &eight, &point}) {
    for (double t : {3.3, 24.1, 37.7, 47.2, 55.0}) {
      const Desired a = EvaluateTrajectory(*s, t - kH), b = EvaluateTrajectory(*s, t + kH),
                    c = EvaluateTrajectory(*s, t);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR((b.p[i] - a.p[i]) / (2 * kH), c.v[i], 1e-7) << "type " << int(s->type) << " t " << t;
        // Ẍ_d (SPEC §7): central difference of Ẋ_d, truncation O(h²), rounding ~1e-16/1e-6
        EXPECT_NEAR((b.v[i] - a.v[i]) / (2 * kH), c.a[i], 1e-7) << "type " << int(s->type) << " t " << t;
      }
    }
  }
}

}  // namespace
}  // namespace ftq
