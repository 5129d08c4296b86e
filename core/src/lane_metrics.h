// Lane masks and the on-the-fly metric sums of a block of the batched simulator (block_runner.h).
// Private to core.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

#include "ftq/pack.h"
#include "ftq/simulate.h"

namespace ftq::internal {

template <class T>
using MaskOf = decltype(std::declval<T>() < std::declval<T>());
inline void SetLaneMask(bool& m, int, bool value) { m = value; }
template <int L>
inline void SetLaneMask(Mask<L>& m, int lane, bool value) {
  m.c[lane / Mask<L>::kW][lane % Mask<L>::kW] = value ? -1 : 0;
}

/// The metric sums of every lane of a block, updated once per step with lane-parallel arithmetic
/// (no loop over lanes). Each lane's sums see exactly the operations of a scalar accumulation.
template <class T>
struct LaneMetrics {
  T ise_pos{0.0}, iae_pos{0.0}, itae_pos{0.0};
  T ise_att{0.0}, iae_att{0.0}, itae_att{0.0};
  T effort_thrust{0.0}, effort_torque{0.0}, max_thrust{0.0};
  T max_pos_sq{0.0}, max_att_sq{0.0}, min_cos_tilt{1.0};
  T last_pos_above{-1.0}, last_att_above{-1.0};  ///< last step index above the settling tolerance

  void Add(double step, double t_rel, double w, const T& pos_sq, const T& att_sq, const T* u,
           const T& cos_tilt, double tol_pos_sq, double tol_att_sq) {
    last_pos_above = Select(pos_sq > tol_pos_sq, T(step), last_pos_above);
    last_att_above = Select(att_sq > tol_att_sq, T(step), last_att_above);
    const T ep = Sqrt(pos_sq), ea = Sqrt(att_sq);
    const double wt = w * t_rel;
    ise_pos = ise_pos + w * pos_sq;
    iae_pos = iae_pos + w * ep;
    itae_pos = itae_pos + wt * ep;
    ise_att = ise_att + w * att_sq;
    iae_att = iae_att + w * ea;
    itae_att = itae_att + wt * ea;
    effort_thrust = effort_thrust + w * (u[0] * u[0]);
    effort_torque = effort_torque + w * (u[1] * u[1] + u[2] * u[2] + u[3] * u[3]);
    max_thrust = Max(max_thrust, u[0]);
    max_pos_sq = Max(max_pos_sq, pos_sq);
    max_att_sq = Max(max_att_sq, att_sq);
    min_cos_tilt = Min(min_cos_tilt, cos_tilt);
  }

  /// Lane `l`'s Metrics over `duration` = `last_step`·dt. `diverged`: the run did not reach t_end,
  /// so nothing settled.
  void Finish(int l, Metrics& m, double duration, double t0, double dt, long long last_step,
              bool diverged) const {
    m.ise_position = LaneOf(ise_pos, l);
    m.iae_position = LaneOf(iae_pos, l);
    m.itae_position = LaneOf(itae_pos, l);
    m.ise_attitude = LaneOf(ise_att, l);
    m.iae_attitude = LaneOf(iae_att, l);
    m.itae_attitude = LaneOf(itae_att, l);
    m.control_effort_thrust = LaneOf(effort_thrust, l);
    m.control_effort_torque = LaneOf(effort_torque, l);
    m.max_thrust = LaneOf(max_thrust, l);
    m.duration = duration;
    // the last sample (t_end) is at or below the tolerance iff the last step above it came earlier
    const double pos_above = LaneOf(last_pos_above, l), att_above = LaneOf(last_att_above, l);
    m.position_settled = !diverged && pos_above < static_cast<double>(last_step);
    m.attitude_settled = !diverged && att_above < static_cast<double>(last_step);
    m.settling_time_position = t0 + (pos_above + 1.0) * dt;
    m.settling_time_attitude = t0 + (att_above + 1.0) * dt;
    m.rms_position = duration > 0 ? std::sqrt(m.ise_position / duration) : 0.0;
    m.rms_attitude = duration > 0 ? std::sqrt(m.ise_attitude / duration) : 0.0;
    m.max_position = std::sqrt(LaneOf(max_pos_sq, l));
    m.max_attitude = std::sqrt(LaneOf(max_att_sq, l));
    m.max_tilt = std::acos(std::clamp(LaneOf(min_cos_tilt, l), -1.0, 1.0));
  }
};

}  // namespace ftq::internal
