// The random disturbances of a block of the batched simulator (block_runner.h): gusts, random
// torque and sensor noise for every lane at once. Private to core; the closed loop reads only the
// step's Exogenous values.
#pragma once

#include <cmath>
#include <cstdint>

#include "ftq/closed_loop.h"
#include "ftq/counter_rng.h"
#include "ftq/params.h"

namespace ftq::internal {

/// The random processes of DisturbanceParams (params.h) for every lane of a block, advanced once
/// per step with lane-parallel arithmetic (issue 13: drawn lane by lane with libm, they cost more
/// than the closed loop). Deviates come from the counter-based generator of ftq/counter_rng.h: the
/// draw of step s uses normals 18·s + j of the lane's stream (seed, noise_stream) — j = 0..11 the
/// sensor noise of (p, v, Θ, Ω), 12..14 the gust drive, 15..17 the torque drive — and s = 0 gives
/// the stationary start of the two coloured processes (j = 0..2 gust, 3..5 torque). Every value is
/// a pure function of (seed, stream, step): any block width, thread count or replay of one
/// instance draws the same bits, and the reference path (T = double) too. A zero σ gives +0.
template <class T>
struct BlockNoise {
  static constexpr int kPairsPerStep = 9;  ///< 18 normal deviates per step
  Exogenous<T> exo;                        ///< this step's values, read by the closed loop
  crng::LaneKeys<T> key;
  T sigma[12];                   ///< σ of the sensor noise of (p, v, Θ, Ω) [m, m/s, rad, rad/s]
  T gust[3], torque[3];          ///< Ornstein–Uhlenbeck states: force [N], torque [N m]
  T gust_drive[3], torque_drive[3];  ///< σ·sqrt(1 − decay²): the stationary σ is kept
  T gust_decay, torque_decay;    ///< exp(−dt/τ)
  T inv_mass;                    ///< of the truth plant [1/kg]
  bool pair_used[kPairsPerStep] = {};  ///< some lane has a non-zero σ in the pair
  std::uint64_t draws = 0;       ///< steps drawn so far

  /// Lane l's parameters (gust and torque hold their stationary σ until Start()).
  void SetLane(int l, const DisturbanceParams& d, std::uint64_t stream, double dt, double mass) {
    key.Set(l, StreamKey(static_cast<std::uint64_t>(d.seed), stream));
    // σ of the step's 18 deviates in draw order: sensor noise of (p, v, Θ, Ω), gust, torque drive
    const Vec3* sig[6] = {&d.noise_position,   &d.noise_velocity, &d.noise_attitude,
                          &d.noise_body_rates, &d.gust_sigma,     &d.torque_sigma};
    double sd[2 * kPairsPerStep];
    for (int j = 0; j < 2 * kPairsPerStep; ++j) sd[j] = (*sig[j / 3])[j % 3];
    for (int i = 0; i < 12; ++i) LaneRef(sigma[i], l) = sd[i];
    const double gd = std::exp(-dt / d.gust_time_constant);
    const double td = std::exp(-dt / d.torque_time_constant);
    LaneRef(gust_decay, l) = gd;
    LaneRef(torque_decay, l) = td;
    LaneRef(inv_mass, l) = 1.0 / mass;
    for (int i = 0; i < 3; ++i) {
      LaneRef(gust[i], l) = d.gust_sigma[i];
      LaneRef(torque[i], l) = d.torque_sigma[i];
      LaneRef(gust_drive[i], l) = d.gust_sigma[i] * std::sqrt(1.0 - gd * gd);
      LaneRef(torque_drive[i], l) = d.torque_sigma[i] * std::sqrt(1.0 - td * td);
    }
    for (int p = 0; p < kPairsPerStep; ++p) {
      pair_used[p] = pair_used[p] || sd[2 * p] > 0.0 || sd[2 * p + 1] > 0.0;
    }
  }

  /// After every lane is set: the stationary start of the coloured processes, then the values of
  /// the first step (t_0).
  void Start() {
    T z[6];
    for (int p = 0; p < 3; ++p) crng::NormalPair(key, p, z[2 * p], z[2 * p + 1]);
    for (int i = 0; i < 3; ++i) {
      gust[i] = Select(gust[i] > 0.0, gust[i] * z[i], T(0.0));
      torque[i] = Select(torque[i] > 0.0, torque[i] * z[3 + i], T(0.0));
    }
    draws = 0;
    Draw();
  }

  /// Fills `exo` with this step's values, then advances the coloured processes.
  void Draw() {
    const std::uint64_t first_pair = kPairsPerStep * ++draws;
    T z[2 * kPairsPerStep];
    for (int p = 0; p < kPairsPerStep; ++p) {
      if (pair_used[p]) {
        crng::NormalPair(key, first_pair + p, z[2 * p], z[2 * p + 1]);
      } else {
        z[2 * p] = z[2 * p + 1] = T(0.0);
      }
    }
    for (int i = 0; i < 12; ++i) exo.noise[i] = Select(sigma[i] > 0.0, sigma[i] * z[i], T(0.0));
    for (int i = 0; i < 3; ++i) {
      exo.force_accel[i] = gust[i] * inv_mass;
      exo.torque[i] = torque[i];
      gust[i] = Select(gust_drive[i] > 0.0, gust_decay * gust[i] + gust_drive[i] * z[12 + i], gust[i]);
      torque[i] = Select(torque_drive[i] > 0.0, torque_decay * torque[i] + torque_drive[i] * z[15 + i],
                         torque[i]);
    }
  }
};

}  // namespace ftq::internal
