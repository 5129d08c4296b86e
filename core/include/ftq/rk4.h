// One classical RK4 step (SPEC §4) for every integrator loop of the project: the simulator's
// driver (core/src/block_runner.h, reference and batched paths), the Lyapunov check's
// reconstruction of the controller states (verify/src/lyapunov.cc) and the plant-only
// integrations of the tests. One order of operations everywhere, so the same inputs give the
// same bits wherever a step is taken.
#pragma once

namespace ftq {

/// x_next = x + h/6 (k1 + 2 k2 + 2 k3 + k4) for N states of any scalar-like T, stage times t,
/// t + h/2, t + h/2, t_next. `t_next` is passed in (t_{k+1} = t_0 + (k+1)·dt exactly, never t + h:
/// trajectory pieces switch at exact times). `k1` is the derivative at (t, x), computed by the
/// caller (it also serves the caller's checks and metrics); `rhs(t_stage, x_stage, dx)` gives the
/// other three. Scratch: `k` receives each stage's derivative (k4 on return; it may be k1's
/// buffer), `ksum` the running k1 + 2 k2 + 2 k3; `x_next` holds the stage states and on return
/// the result (it must not alias x).
template <int N, class T, class Rhs>
inline void Rk4Step(Rhs&& rhs, double t, double h, double t_next, const T* x, const T* k1,
                    T* x_next, T* k, T* ksum) {
  const double half = 0.5 * h;
  for (int i = 0; i < N; ++i) {
    ksum[i] = k1[i];
    x_next[i] = x[i] + half * k1[i];
  }
  rhs(t + half, x_next, k);  // k2
  for (int i = 0; i < N; ++i) {
    ksum[i] = ksum[i] + 2.0 * k[i];
    x_next[i] = x[i] + half * k[i];
  }
  rhs(t + half, x_next, k);  // k3
  for (int i = 0; i < N; ++i) {
    ksum[i] = ksum[i] + 2.0 * k[i];
    x_next[i] = x[i] + h * k[i];
  }
  rhs(t_next, x_next, k);  // k4
  const double sixth = h / 6.0;
  for (int i = 0; i < N; ++i) x_next[i] = x[i] + sixth * (ksum[i] + k[i]);
}

}  // namespace ftq
