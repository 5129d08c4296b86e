// Desired trajectories with analytic derivatives (SPEC §3 and the project's own additions).
#pragma once

#include "ftq/params.h"

namespace ftq {

/// Desired position, velocity and yaw at one instant.
struct Desired {
  double p[3];  ///< X_d [m]
  double v[3];  ///< Ẋ_d [m/s]
  double yaw;   ///< ψ_d [rad]
};

/// X_d(t), Ẋ_d(t). For the paper trajectory, t < 20 s belongs to the first piece and t = 20 s to the
/// second (SPEC §4: pieces switch at exact times); after 50 s the vehicle holds the landing point.
Desired EvaluateTrajectory(const TrajectorySpec& spec, double t);

}  // namespace ftq
