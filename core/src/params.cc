#include "ftq/params.h"

#include "ftq/format.h"
#include "ftq/limits.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ftq {
namespace {

std::string Num(double x) { return FormatNumber(x); }

/// The text of a broken rule, joined only when it is reported: "rho11" + " > 0".
struct Rule {
  const char* head;
  const char* tail = "";
};

/// RequireField for "prefix.field" (and a component of a vector): the path is joined only on
/// failure, so a batch of thousands of instances validates without allocating.
void Require(bool ok, const std::string& prefix, const char* field, double value, Rule rule,
             int component = -1) {
  if (ok && !std::isnan(value)) return;
  const std::string path = prefix + "." + field;
  std::string message = Violation(path, Num(value), std::string(rule.head) + rule.tail);
  if (component >= 0) message += " (component " + std::to_string(component) + ")";
  throw FieldError(path, message);
}

void RequireAll(const Vec3& v, const std::string& prefix, const char* field, bool (*ok)(double),
                Rule rule) {
  for (int i = 0; i < 3; ++i) Require(ok(v[i]), prefix, field, v[i], rule, i);
}

bool Positive(double x) { return x > 0.0 && std::isfinite(x); }
bool NonNegative(double x) { return x >= 0.0 && std::isfinite(x); }
bool Finite(double x) { return std::isfinite(x); }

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
    if (!NonNegative(h[i])) {
      throw FieldError(path, Violation(path, Num(h[i]), "half-width >= 0 (component " + std::to_string(i) + ")"));
    }
  }
}

void PlantParams::Validate(const std::string& p) const {
  Require(Positive(mass), p, "mass", mass, {"mass > 0"});
  Require(Positive(gravity), p, "gravity", gravity, {"gravity > 0"});
  RequireAll(inertia, p, "inertia", Positive, {"inertia > 0"});
  Require(NonNegative(rotor_inertia), p, "rotor_inertia", rotor_inertia, {"rotor_inertia >= 0"});
  Require(Positive(thrust_coefficient), p, "thrust_coefficient", thrust_coefficient,
          {"thrust_coefficient > 0"});
  Require(Positive(torque_coefficient), p, "torque_coefficient", torque_coefficient,
          {"torque_coefficient > 0"});
  Require(Positive(arm_length), p, "arm_length", arm_length, {"arm_length > 0"});
  Require(NonNegative(drag_coefficient), p, "drag_coefficient", drag_coefficient,
          {"drag_coefficient >= 0"});
  Require(Positive(max_rotor_speed), p, "max_rotor_speed", max_rotor_speed,
          {"max_rotor_speed > 0"});
  RequireAll(wind_force, p, "wind_force", Finite, {"a finite value"});
  RequireAll(body_torque, p, "body_torque", Finite, {"a finite value"});
}

void Gains::Validate(const std::string& p) const {
  const std::pair<const char*, const Vec3*> vectors[] = {
      {"rho11", &rho11},       {"rho12", &rho12},       {"rho21", &rho21},
      {"rho22", &rho22},       {"lambda11", &lambda11}, {"lambda12", &lambda12},
      {"lambda21", &lambda21}, {"lambda22", &lambda22}, {"beta_att", &beta_att},
      {"beta_pos", &beta_pos}};
  for (const auto& [name, v] : vectors) {
    RequireAll(*v, p, name, Positive, {name, " > 0"});
  }
  // μ = ν = 1 together is the linear ablation of SPEC §7 (simulation only; no T_max exists)
  if (!linear_ablation()) {
    Require(mu > 1.0 && std::isfinite(mu), p, "mu", mu, {"mu > 1 (or mu = nu = 1, the linear ablation)"});
    Require(nu > 0.0 && nu < 1.0, p, "nu", nu, {"0 < nu < 1 (or mu = nu = 1, the linear ablation)"});
    // sig^(2ν−1) needs 2ν − 1 > 0 to vanish at 0 (otherwise the law is singular at the origin).
    Require(nu > 0.5, p, "nu", nu, {"nu > 0.5 (the exponent 2nu-1 must be positive)"});
  }
  Require(Positive(eps1), p, "eps1", eps1, {"eps1 > 0"});
  Require(Positive(eps2), p, "eps2", eps2, {"eps2 > 0"});
  Require(Positive(a), p, "a", a, {"a > 0"});
  Require(Positive(a_tilde), p, "a_tilde", a_tilde, {"a_tilde > 0"});
}

void PidGains::Validate(const std::string& p) const {
  RequireAll(kp_pos, p, "kp_pos", Positive, {"kp_pos > 0"});
  RequireAll(kd_pos, p, "kd_pos", Positive, {"kd_pos > 0"});
  RequireAll(ki_pos, p, "ki_pos", NonNegative, {"ki_pos >= 0"});
  RequireAll(kp_att, p, "kp_att", Positive, {"kp_att > 0"});
  RequireAll(kd_att, p, "kd_att", Positive, {"kd_att > 0"});
  RequireAll(ki_att, p, "ki_att", NonNegative, {"ki_att >= 0"});
}

void Se3Gains::Validate(const std::string& p) const {
  RequireAll(kx, p, "kx", Positive, {"kx > 0"});
  RequireAll(kv, p, "kv", Positive, {"kv > 0"});
  RequireAll(kr, p, "kr", Positive, {"kr > 0"});
  RequireAll(komega, p, "komega", Positive, {"komega > 0"});
}

void ControllerOptions::Validate(const std::string& p) const {
  Require(kappa > 0.0 && kappa <= 1.0, p, "kappa", kappa, {"0 < kappa <= 1"});
  Require(tilt_max > 0.0 && tilt_max < M_PI / 2, p, "tilt_max", tilt_max, {"0 < tilt_max < pi/2"});
  Require(Positive(filter_bandwidth), p, "filter_bandwidth", filter_bandwidth,
          {"filter_bandwidth > 0"});
  Require(NonNegative(control_rate), p, "control_rate", control_rate,
          {"control_rate >= 0 (0 = continuous)"});
}

void TrajectorySpec::Validate(const std::string& p) const {
  RequireAll(position, p, "position", Finite, {"a finite value"});
  Require(Finite(yaw), p, "yaw", yaw, {"a finite value"});
  Require(Positive(radius), p, "radius", radius, {"radius > 0"});
  Require(Finite(angular_rate) && angular_rate != 0.0, p, "angular_rate", angular_rate,
          {"angular_rate != 0"});
  Require(Finite(climb_rate), p, "climb_rate", climb_rate, {"a finite value"});
}

void InitialState::Validate(const std::string& p) const {
  RequireAll(position, p, "position", Finite, {"a finite value"});
  RequireAll(velocity, p, "velocity", Finite, {"a finite value"});
  RequireAll(attitude, p, "attitude", Finite, {"a finite value"});
  RequireAll(body_rates, p, "body_rates", Finite, {"a finite value"});
  RequireAll(vartheta_hat, p, "vartheta_hat", NonNegative, {"vartheta_hat >= 0"});
  RequireAll(theta_hat, p, "theta_hat", NonNegative, {"theta_hat >= 0"});
}

void SimOptions::Validate(const std::string& p) const {
  Require(Finite(t_start), p, "t_start", t_start, {"a finite value"});
  Require(Finite(t_end) && t_end > t_start, p, "t_end", t_end, {"t_end > t_start"});
  Require(Positive(dt), p, "dt", dt, {"dt > 0"});
  // Bounded before anything is allocated or simulated: dt: 1e-300 or t_end: 1e12 would otherwise
  // run for ever (and overflow llround in steps()).
  const double n_steps = (t_end - t_start) / dt;
  if (!WithinLimit(kMaxSteps, n_steps)) {
    const bool long_flight = dt >= 1e-6;  // blame the key a user most likely mistyped
    const std::string path = p + (long_flight ? ".t_end" : ".dt");
    throw FieldError(path, Violation(path, Num(long_flight ? t_end : dt),
                                     LimitRule(kMaxSteps, "(t_end - t_start)/dt") + "; here it is " + Num(n_steps)));
  }
  // Time is t_start + k dt: far from the origin a double cannot resolve a step (t_start: 1e17 "diverges"
  // at once). Require the spacing of doubles at the largest |t| to be below dt / 1e6.
  auto spacing_at = [](double t) { return std::nextafter(std::fabs(t), INFINITY) - std::fabs(t); };
  const double t_abs = std::max(std::fabs(t_start), std::fabs(t_end));
  const double spacing = spacing_at(t_abs);
  if (!(spacing <= dt * 1e-6)) {
    const bool start = !(spacing_at(t_start) <= dt * 1e-6);  // blame t_start when it alone fails
    const std::string path = p + (start ? ".t_start" : ".t_end");
    throw FieldError(path, Violation(path, Num(start ? t_start : t_end),
                                     "time resolution: doubles near " + Num(t_abs) + " s are " +
                                         Num(spacing) + " s apart, more than dt/1e6 = " +
                                         Num(dt * 1e-6) + " s (move the time origin closer to 0)"));
  }
  Require(WholeMultiple(t_end - t_start, dt), p, "dt", dt,
          {"(t_end - t_start)/dt is a whole number"});
  Require(WholeMultiple(record_interval, dt), p, "record_interval", record_interval,
          {"record_interval is a whole multiple of dt"});
  const double rows = n_steps / std::round(record_interval / dt) + 1;
  if (!WithinLimit(kMaxRecordedRows, rows)) {
    const std::string path = p + ".record_interval";
    throw FieldError(path, Violation(path, Num(record_interval),
                                     LimitRule(kMaxRecordedRows, "(t_end - t_start)/record_interval + 1") +
                                         "; here it is " + Num(rows)));
  }
  Require(Positive(max_position_error), p, "max_position_error", max_position_error,
          {"max_position_error > 0"});
  Require(divergence_angle_deg > 0.0 && divergence_angle_deg < 90.0, p, "divergence_angle_deg",
          divergence_angle_deg, {"0 < divergence_angle_deg < 90"});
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
    for (double x : *v) {
      if (x != 0.0) return true;
    }
  }
  return false;
}

void DisturbanceParams::Validate(const std::string& p) const {
  Require(seed >= 0 && seed == std::floor(seed) && seed < 9.007199254740992e15, p, "seed", seed,
          {"a whole number >= 0"});
  RequireAll(gust_sigma, p, "gust_sigma", NonNegative, {"gust_sigma >= 0"});
  Require(Positive(gust_time_constant), p, "gust_time_constant", gust_time_constant,
          {"gust_time_constant > 0"});
  RequireAll(torque_sigma, p, "torque_sigma", NonNegative, {"torque_sigma >= 0"});
  Require(Positive(torque_time_constant), p, "torque_time_constant", torque_time_constant,
          {"torque_time_constant > 0"});
  RequireAll(noise_position, p, "noise_position", NonNegative, {"noise_position >= 0"});
  RequireAll(noise_velocity, p, "noise_velocity", NonNegative, {"noise_velocity >= 0"});
  RequireAll(noise_attitude, p, "noise_attitude", NonNegative, {"noise_attitude >= 0"});
  RequireAll(noise_body_rates, p, "noise_body_rates", NonNegative, {"noise_body_rates >= 0"});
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
    Require(std::fabs(initial.attitude[i]) < limit, "initial", "attitude", initial.attitude[i],
            {"|roll|, |pitch| < simulation.divergence_angle_deg"});
  }
  if (controller.control_rate > 0.0) {
    Require(WholeMultiple(1.0 / controller.control_rate, simulation.dt), "controller",
            "control_rate", controller.control_rate,
            {"1/control_rate is a whole multiple of simulation.dt"});
  }
}

}  // namespace ftq
