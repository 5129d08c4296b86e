#include "ftq/params.h"

#include "ftq/format.h"
#include "ftq/limits.h"

#include <algorithm>
#include <cmath>

namespace ftq {
namespace {

std::string Num(double x) { return FormatNumber(x); }

bool IsPositive(double x) { return x > 0.0 && std::isfinite(x); }
bool IsNonNegative(double x) { return x >= 0.0 && std::isfinite(x); }
bool IsFinite(double x) { return std::isfinite(x); }

/// The rules of one struct's fields, "prefix.field = value violates rule" (and the component of a
/// vector): the path and the rule (rule + tail: "rho11" + " > 0") are joined only on failure, so a
/// batch of thousands of instances validates without allocating. A NaN never passes.
struct Fields {
  const std::string& prefix;

  void Require(bool ok, const char* field, double value, const char* rule, const char* tail = "",
               int component = -1) const {
    if (ok && !std::isnan(value)) return;
    const std::string path = prefix + "." + field;
    std::string message = Violation(path, Num(value), std::string(rule) + tail);
    if (component >= 0) message += " (component " + std::to_string(component) + ")";
    throw FieldError(path, message);
  }
  void Each(const char* field, double x, bool (*ok)(double), const char* rule, const char* tail) const {
    Require(ok(x), field, x, rule, tail);
  }
  void Each(const char* field, const Vec3& v, bool (*ok)(double), const char* rule, const char* tail) const {
    for (int i = 0; i < 3; ++i) Require(ok(v[i]), field, v[i], rule, tail, i);
  }
  /// "field > 0", "field >= 0", "a finite value": for a number or each component of a Vec3.
  template <class X>
  void Positive(const char* field, const X& x) const { Each(field, x, IsPositive, field, " > 0"); }
  template <class X>
  void NonNegative(const char* field, const X& x) const { Each(field, x, IsNonNegative, field, " >= 0"); }
  template <class X>
  void Finite(const char* field, const X& x) const { Each(field, x, IsFinite, "a finite value", ""); }
};

/// n·step ≈ span for a whole n ≥ 1 (relative 1e-9), the rule for dt and every interval built on it.
bool WholeMultiple(double span, double step) {
  if (!(span > 0.0) || !(step > 0.0)) return false;
  const double n = std::round(span / step);
  return n >= 1.0 && std::fabs(n * step - span) <= 1e-9 * std::max(1.0, std::fabs(span));
}

}  // namespace

std::string Violation(const std::string& path, const std::string& value, std::string_view rule) {
  return path + " = " + value + " violates " + std::string(rule);
}

void RequireField(bool ok, const std::string& path, double value, std::string_view rule) {
  if (!ok || std::isnan(value)) throw FieldError(path, Violation(path, Num(value), rule));
}

void RequireFieldText(bool ok, const std::string& path, const std::string& value, std::string_view rule) {
  if (!ok) throw FieldError(path, Violation(path, value, rule));
}

void RequireHalfWidths(const Vec3& h, const std::string& path) {
  for (int i = 0; i < 3; ++i) {
    if (!IsNonNegative(h[i])) {
      RequireField(false, path, h[i], "half-width >= 0 (component " + std::to_string(i) + ")");
    }
  }
}

void PlantParams::Validate(const std::string& p) const {
  const Fields f{p};
  f.Positive("mass", mass);
  f.Positive("gravity", gravity);
  f.Positive("inertia", inertia);
  f.NonNegative("rotor_inertia", rotor_inertia);
  f.Positive("thrust_coefficient", thrust_coefficient);
  f.Positive("torque_coefficient", torque_coefficient);
  f.Positive("arm_length", arm_length);
  f.NonNegative("drag_coefficient", drag_coefficient);
  f.Positive("max_rotor_speed", max_rotor_speed);
  f.Finite("wind_force", wind_force);
  f.Finite("body_torque", body_torque);
}

void Gains::Validate(const std::string& p) const {
  const Fields f{p};
  const std::pair<const char*, const Vec3*> vectors[] = {
      {"rho11", &rho11},       {"rho12", &rho12},       {"rho21", &rho21},
      {"rho22", &rho22},       {"lambda11", &lambda11}, {"lambda12", &lambda12},
      {"lambda21", &lambda21}, {"lambda22", &lambda22}, {"beta_att", &beta_att},
      {"beta_pos", &beta_pos}};
  for (const auto& [name, v] : vectors) f.Positive(name, *v);
  // μ = ν = 1 together is the linear ablation of SPEC §7 (simulation only; no T_max exists)
  if (!linear_ablation()) {
    f.Require(mu > 1.0 && std::isfinite(mu), "mu", mu, "mu > 1 (or mu = nu = 1, the linear ablation)");
    f.Require(nu > 0.0 && nu < 1.0, "nu", nu, "0 < nu < 1 (or mu = nu = 1, the linear ablation)");
    // sig^(2ν−1) needs 2ν − 1 > 0 to vanish at 0 (otherwise the law is singular at the origin).
    f.Require(nu > 0.5, "nu", nu, "nu > 0.5 (the exponent 2nu-1 must be positive)");
  }
  f.Positive("eps1", eps1);
  f.Positive("eps2", eps2);
  f.Positive("a", a);
  f.Positive("a_tilde", a_tilde);
}

void PidGains::Validate(const std::string& p) const {
  const Fields f{p};
  f.Positive("kp_pos", kp_pos);
  f.Positive("kd_pos", kd_pos);
  f.NonNegative("ki_pos", ki_pos);
  f.Positive("kp_att", kp_att);
  f.Positive("kd_att", kd_att);
  f.NonNegative("ki_att", ki_att);
}

void Se3Gains::Validate(const std::string& p) const {
  const Fields f{p};
  f.Positive("kx", kx);
  f.Positive("kv", kv);
  f.Positive("kr", kr);
  f.Positive("komega", komega);
}

void ControllerOptions::Validate(const std::string& p) const {
  const Fields f{p};
  f.Require(kappa > 0.0 && kappa <= 1.0, "kappa", kappa, "0 < kappa <= 1");
  f.Require(tilt_max > 0.0 && tilt_max < M_PI / 2, "tilt_max", tilt_max, "0 < tilt_max < pi/2");
  f.Positive("filter_bandwidth", filter_bandwidth);
  f.Require(IsNonNegative(control_rate), "control_rate", control_rate,
            "control_rate >= 0 (0 = continuous)");
}

void TrajectorySpec::Validate(const std::string& p) const {
  const Fields f{p};
  f.Finite("position", position);
  f.Finite("yaw", yaw);
  f.Positive("radius", radius);
  f.Require(IsFinite(angular_rate) && angular_rate != 0.0, "angular_rate", angular_rate,
            "angular_rate != 0");
  f.Finite("climb_rate", climb_rate);
}

void InitialState::Validate(const std::string& p) const {
  const Fields f{p};
  f.Finite("position", position);
  f.Finite("velocity", velocity);
  f.Finite("attitude", attitude);
  f.Finite("body_rates", body_rates);
  f.NonNegative("vartheta_hat", vartheta_hat);
  f.NonNegative("theta_hat", theta_hat);
}

void SimOptions::Validate(const std::string& p) const {
  const Fields f{p};
  f.Finite("t_start", t_start);
  f.Require(IsFinite(t_end) && t_end > t_start, "t_end", t_end, "t_end > t_start");
  f.Positive("dt", dt);
  // Bounded before anything is allocated or simulated: dt: 1e-300 or t_end: 1e12 would otherwise
  // run for ever (and overflow llround in steps()).
  const double n_steps = (t_end - t_start) / dt;
  if (!WithinLimit(kMaxSteps, n_steps)) {
    const bool long_flight = dt >= 1e-6;  // blame the key a user most likely mistyped
    RequireField(false, p + (long_flight ? ".t_end" : ".dt"), long_flight ? t_end : dt,
                 LimitRule(kMaxSteps, "(t_end - t_start)/dt") + "; here it is " + Num(n_steps));
  }
  // Time is t_start + k dt: far from the origin a double cannot resolve a step (t_start: 1e17 "diverges"
  // at once). Require the spacing of doubles at the largest |t| to be below dt / 1e6.
  auto spacing_at = [](double t) { return std::nextafter(std::fabs(t), INFINITY) - std::fabs(t); };
  const double t_abs = std::max(std::fabs(t_start), std::fabs(t_end));
  const double spacing = spacing_at(t_abs);
  if (!(spacing <= dt * 1e-6)) {
    const bool start = !(spacing_at(t_start) <= dt * 1e-6);  // blame t_start when it alone fails
    RequireField(false, p + (start ? ".t_start" : ".t_end"), start ? t_start : t_end,
                 "time resolution: doubles near " + Num(t_abs) + " s are " + Num(spacing) +
                     " s apart, more than dt/1e6 = " + Num(dt * 1e-6) +
                     " s (move the time origin closer to 0)");
  }
  f.Require(WholeMultiple(t_end - t_start, dt), "dt", dt, "(t_end - t_start)/dt is a whole number");
  f.Require(WholeMultiple(record_interval, dt), "record_interval", record_interval,
            "record_interval is a whole multiple of dt");
  const double rows = n_steps / std::round(record_interval / dt) + 1;
  if (!WithinLimit(kMaxRecordedRows, rows)) {
    RequireField(false, p + ".record_interval", record_interval,
                 LimitRule(kMaxRecordedRows, "(t_end - t_start)/record_interval + 1") +
                     "; here it is " + Num(rows));
  }
  f.Positive("max_position_error", max_position_error);
  f.Require(divergence_angle_deg > 0.0 && divergence_angle_deg < 90.0, "divergence_angle_deg",
            divergence_angle_deg, "0 < divergence_angle_deg < 90");
}

long long SimOptions::steps() const { return std::llround((t_end - t_start) / dt); }
long long SimOptions::record_every() const { return std::llround(record_interval / dt); }

long long ControlEvery(const ControllerOptions& c, const SimOptions& s) {
  if (c.control_rate <= 0.0) return 1;
  return std::llround(1.0 / (c.control_rate * s.dt));
}

bool DisturbanceParams::any() const {
  for (const Vec3* v : {&gust_sigma, &torque_sigma, &noise_position, &noise_velocity,
                        &noise_attitude, &noise_body_rates}) {
    if (*v != Vec3{}) return true;  // elementwise: -0 counts as 0, a NaN does not
  }
  return false;
}

void DisturbanceParams::Validate(const std::string& p) const {
  const Fields f{p};
  f.Require(seed >= 0 && seed == std::floor(seed) && seed < 9.007199254740992e15, "seed", seed,
            "a whole number >= 0");
  f.NonNegative("gust_sigma", gust_sigma);
  f.Positive("gust_time_constant", gust_time_constant);
  f.NonNegative("torque_sigma", torque_sigma);
  f.Positive("torque_time_constant", torque_time_constant);
  f.NonNegative("noise_position", noise_position);
  f.NonNegative("noise_velocity", noise_velocity);
  f.NonNegative("noise_attitude", noise_attitude);
  f.NonNegative("noise_body_rates", noise_body_rates);
}

void Scenario::Validate() const {
  disturbances.Validate();
  plant.Validate();
  gains.Validate();
  pid.Validate();
  se3.Validate();
  controller.Validate();
  trajectory.Validate();
  initial.Validate();
  simulation.Validate();
  const double limit = simulation.divergence_angle_deg * M_PI / 180.0;
  for (int i = 0; i < 2; ++i) {
    Fields{"initial"}.Require(std::fabs(initial.attitude[i]) < limit, "attitude", initial.attitude[i],
                              "|roll|, |pitch| < simulation.divergence_angle_deg");
  }
  if (controller.control_rate > 0.0) {
    Fields{"controller"}.Require(WholeMultiple(1.0 / controller.control_rate, simulation.dt), "control_rate",
                                 controller.control_rate,
                                 "1/control_rate is a whole multiple of simulation.dt");
  }
}

}  // namespace ftq
