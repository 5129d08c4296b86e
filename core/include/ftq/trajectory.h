// Desired trajectories with analytic derivatives (SPEC §3 and the project's own additions).
#pragma once

#include "ftq/params.h"

namespace ftq {

/// Desired position, its first two derivatives and yaw at one instant, for any scalar-like T
/// (double from EvaluateTrajectory; one value per lane in a batched block).
template <class T>
struct DesiredT {
  T p[3];    ///< X_d [m]
  T v[3];    ///< Ẋ_d [m/s]
  T yaw;     ///< ψ_d [rad]
  T a[3]{};  ///< Ẍ_d [m/s²], analytic inside each piece (SPEC §7: pid and se3 feed-forward; not ftbnn)
};
using Desired = DesiredT<double>;

/// X_d(t), Ẋ_d(t), Ẍ_d(t). For the paper trajectory, t < 20 s belongs to the first piece and t = 20 s to the
/// second (SPEC §4: pieces switch at exact times); after 50 s the vehicle holds the landing point.
Desired EvaluateTrajectory(const TrajectorySpec& spec, double t);

}  // namespace ftq
