#include "ftq/trajectory.h"

#include <cmath>

namespace ftq {
namespace {

Desired Paper(double t) {
  // SPEC §3, θ̄ = π/4, r = 1. The spiral uses t in radians as printed (cos t, not cos(t − 30)).
  constexpr double kThetaBar = M_PI / 4;
  constexpr double kR = 1.0;
  Desired d{};
  if (t < 20.0) {
    d = {{0.0, 0.0, t}, {0.0, 0.0, 1.0}, 0.0};
  } else if (t < 30.0) {
    const double s = t - 20.0;
    d = {{s * std::cos(kThetaBar), s * std::sin(kThetaBar), 20.0},
         {std::cos(kThetaBar), std::sin(kThetaBar), 0.0},
         0.0};
  } else if (t < 45.0) {
    d = {{10.0 + kR * std::cos(t), 11.0 + kR * std::sin(t), 20.0 - (t - 30.0)},
         {-kR * std::sin(t), kR * std::cos(t), -1.0},
         0.0,
         {-kR * std::cos(t), -kR * std::sin(t), 0.0}};
  } else {
    // Ẍ_d = 0 on the straight pieces (SPEC §7); the default member initialiser leaves it zero.
    // The printed z_d = −t is read as 50 − t: continuous at 45 s, on the ground at 50 s (SPEC §3).
    const double z = t <= 50.0 ? 50.0 - t : 0.0;
    const double vz = t <= 50.0 ? -1.0 : 0.0;
    d = {{10.0 + kR * std::cos(45.0), 11.0 + kR * std::sin(45.0), z}, {0.0, 0.0, vz}, 0.0};
  }
  return d;
}

}  // namespace

Desired EvaluateTrajectory(const TrajectorySpec& s, double t) {
  Desired d{};
  switch (s.type) {
    case TrajectoryType::kPaper:
      d = Paper(t);
      break;
    case TrajectoryType::kSetpoint:
      d = {{s.position[0], s.position[1], s.position[2]}, {0.0, 0.0, 0.0}, 0.0};
      break;
    case TrajectoryType::kHelix: {
      const double w = s.angular_rate, r = s.radius;
      d = {{s.position[0] + r * std::cos(w * t), s.position[1] + r * std::sin(w * t),
            s.position[2] + s.climb_rate * t},
           {-r * w * std::sin(w * t), r * w * std::cos(w * t), s.climb_rate},
           0.0,
           {-r * w * w * std::cos(w * t), -r * w * w * std::sin(w * t), 0.0}};
      break;
    }
    case TrajectoryType::kFigureEight: {
      const double w = s.angular_rate, r = s.radius;
      d = {{s.position[0] + r * std::sin(w * t), s.position[1] + 0.5 * r * std::sin(2 * w * t),
            s.position[2]},
           {r * w * std::cos(w * t), r * w * std::cos(2 * w * t), 0.0},
           0.0,
           {-r * w * w * std::sin(w * t), -2.0 * r * w * w * std::sin(2 * w * t), 0.0}};
      break;
    }
  }
  d.yaw = s.yaw;
  return d;
}

}  // namespace ftq
