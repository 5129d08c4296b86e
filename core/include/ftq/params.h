// Scenario configuration: plain aggregates with in-class defaults (SPEC §2–§4, Table 1 of the paper).
//
// One field list per struct (the Visit* functions at the bottom) serves the YAML reader, the YAML and
// JSON writers and `--set` overrides; Validate() names the field, the value and the broken rule.
#pragma once

#include <array>
#include <concepts>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ftq {

using Vec3 = std::array<double, 3>;

/// A configuration value that breaks a rule. `path` is the dotted key ("gains.mu") so that the
/// scenario reader can point at the line that set it.
class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string path, const std::string& message)
      : std::invalid_argument(message), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// "path = value violates rule": the one wording of a rejected configuration value, whether it came
/// from a scenario, tuning, study or verify-option file, a --set override or a dedicated flag (the
/// reader puts "FILE:LINE: " or "--flag: " in front).
std::string Violation(const std::string& path, const std::string& value, std::string_view rule);
/// Throws FieldError(path, Violation(path, value, rule)) unless ok; a NaN never passes. Every
/// Validate() of a configuration struct checks its rules with these; the message is built only on
/// failure.
void RequireField(bool ok, const std::string& path, double value, std::string_view rule);
void RequireFieldText(bool ok, const std::string& path, const std::string& value, std::string_view rule);
template <std::integral I>
void RequireField(bool ok, const std::string& path, I value, std::string_view rule) {
  if (!ok) RequireFieldText(false, path, std::to_string(value), rule);
}
/// The rule of every half-width of a perturbation box (verify's sampling, a tuning scenario set):
/// each component finite and >= 0.
void RequireHalfWidths(const Vec3& h, const std::string& path);

enum class GyroModel {
  kSigned,  ///< Ω_r = ϖ1 − ϖ2 + ϖ3 − ϖ4 (rotor pairs spin in opposite senses), SPEC §2 default
  kPaper,   ///< Ω_r = Σ ϖi, the unsigned sum printed in Remark 3
};

struct PlantParams {
  double mass = 0.5;                                  ///< m [kg], > 0
  double gravity = 9.806;                             ///< g [m/s²], > 0
  Vec3 inertia{4.6235e-3, 4.6235e-3, 6.2546e-3};      ///< (Jx, Jy, Jz) [kg m²], > 0
  double rotor_inertia = 6.0354e-5;                   ///< J_rz [kg m²], ≥ 0
  double thrust_coefficient = 4.0298e-5;              ///< C_T [N s²], > 0
  double torque_coefficient = 3.531e-7;               ///< C_Q [N m s²], > 0
  double arm_length = 0.2;                            ///< l [m], > 0
  double drag_coefficient = 5.623e-4;                 ///< C_da [kg/m], ≥ 0: f_uc = −C_da ‖v‖ v
  GyroModel gyro = GyroModel::kSigned;                ///< rotor speed sum in τ_uc (SPEC §2)
  bool actuator_limits = false;                       ///< clamp ϖi² to [0, ϖ_max²]
  double max_rotor_speed = 400.0;                     ///< ϖ_max [rad/s], > 0 (hover needs ≈ 174)
  Vec3 wind_force{0.0, 0.0, 0.0};                     ///< constant force added to m v̇ [N], world frame
  Vec3 body_torque{0.0, 0.0, 0.0};                    ///< constant torque added to J Ω̇ [N m], body frame
  void Validate(const std::string& prefix = "plant") const;
};

/// Every gain of SPEC §4. Per-axis gains are (x, y, z) for the position loop and (φ, θ, ψ) for the
/// attitude loop. Defaults are Table 1.
struct Gains {
  Vec3 rho11{21, 21, 21}, rho12{3, 3, 3}, rho21{21, 21, 21}, rho22{3, 3, 3};              ///< attitude, > 0
  Vec3 lambda11{21, 21, 21}, lambda12{3, 3, 3}, lambda21{21, 21, 21}, lambda22{3, 3, 3};  ///< position, > 0
  Vec3 beta_att{7, 7, 7};  ///< attitude adaptation gains β (multiply the law, eq. 33), > 0
  Vec3 beta_pos{7, 7, 7};  ///< position adaptation gains β (eq. 45), > 0
  double mu = 1.01;        ///< μ > 1, or μ = ν = 1 (linear ablation, simulation only: no T_max)
  double nu = 0.99;        ///< 0.5 < ν < 1, or μ = ν = 1
  double eps1 = 0.1;       ///< ε1 > 0, switching radius of the attitude virtual control (eq. 19)
  double eps2 = 0.1;       ///< ε2 > 0, switching radius of the position virtual control (eq. 43)
  double a = 1.0;          ///< a > 0 (eqs. 28–33)
  double a_tilde = 1.0;    ///< ã > 0 (eqs. 44–45)
  void Validate(const std::string& prefix = "gains") const;
  /// μ = ν = 1: sig^1 is linear and A(z) = −k2 z on both sides of ε (SPEC §7 ablation).
  bool linear_ablation() const { return mu == 1.0 && nu == 1.0; }
};

/// Cascaded PID of SPEC §7 (`controller.type: pid`). Position gains per axis (x, y, z) act on the
/// commanded acceleration Ũ = ẍ_d + K_p (x_d − p) + K_d (ẋ_d − v) + K_i ∫(x_d − p) dt; attitude
/// gains per axis (φ, θ, ψ) on U_j = J_j [k_p,j (Θ_d,j − Θ_j) − k_d,j Ω_j + k_i,j ∫(Θ_d,j − Θ_j) dt].
/// Defaults, chosen by simulation, fly the paper scenario to the end (docs/scenario-reference.md;
/// tests/core/batch_test.cc holds them to it).
struct PidGains {
  Vec3 kp_pos{4, 4, 4};        ///< K_p [1/s²], > 0
  Vec3 kd_pos{3, 3, 3};        ///< K_d [1/s], > 0
  Vec3 ki_pos{0.5, 0.5, 0.5};  ///< K_i [1/s³], ≥ 0
  Vec3 kp_att{400, 400, 100};  ///< k_p [1/s²], > 0
  Vec3 kd_att{36, 36, 18};     ///< k_d [1/s], > 0
  Vec3 ki_att{0, 0, 0};        ///< k_i [1/s³], ≥ 0
  void Validate(const std::string& prefix = "pid") const;
};

/// Geometric tracking controller of Lee, Leok and McClamroch (CDC 2010), z up, SPEC §7
/// (`controller.type: se3`). Per-axis (diagonal) gains: k_x, k_v per world axis (x, y, z), k_R, k_Ω
/// per body axis. F = −k_x e_x − k_v e_v + m g e3 + m ẍ_d; (U2, U3, U4) = −k_R e_R − k_Ω Ω + Ω × JΩ.
/// Defaults, chosen by simulation, fly the paper scenario to the end.
struct Se3Gains {
  Vec3 kx{2, 2, 2};                 ///< k_x [N/m], > 0
  Vec3 kv{1.5, 1.5, 1.5};           ///< k_v [N s/m], > 0
  Vec3 kr{1.85, 1.85, 0.6};         ///< k_R [N m], > 0 (per unit of e_R)
  Vec3 komega{0.17, 0.17, 0.11};    ///< k_Ω [N m s], > 0
  void Validate(const std::string& prefix = "se3") const;
};

/// Which control law flies the vehicle (SPEC §7). Each has its own gain block: `gains` (ftbnn),
/// `pid`, `se3`. One batch block flies one type (static dispatch).
enum class ControllerType {
  kFtbnn,  ///< the paper's fixed-time adaptive neural backstepping law, SPEC §4
  kPid,    ///< cascaded PID, SPEC §7
  kSe3,    ///< geometric SE(3) tracking (Lee, Leok, McClamroch 2010), SPEC §7
};

enum class Switching {
  kPerComponent,  ///< switch each component on |z_i| < ε: α is C¹ as Remark 2 intends (default)
  kNorm,          ///< switch all components on ‖Z‖ < ε, as printed in eqs. (19), (43)
};

struct ControllerOptions {
  ControllerType type = ControllerType::kFtbnn;  ///< control law (SPEC §7); its gains: gains, pid, se3
  /// ftbnn only: false = the `network: off` ablation (ϑ̂ = θ̂ ≡ 0, the ‖S‖² terms dropped; SPEC §7)
  bool network = true;
  Switching switching = Switching::kPerComponent;
  bool safeguard = true;            ///< thrust-direction safeguard before eq. (3) (SPEC §4)
  double kappa = 0.1;               ///< safeguard: Ũz + g ≥ κ g, 0 < κ ≤ 1
  double tilt_max = 0.6;            ///< safeguard: commanded tilt ≤ tilt_max [rad], in (0, π/2)
  double filter_bandwidth = 60.0;   ///< command filter s [1/s], > 0 (Remark 3; the paper's "n = 60")
  double control_rate = 0.0;        ///< [Hz]; 0 = control evaluated inside the RK4 stages; > 0 = ZOH
  void Validate(const std::string& prefix = "controller") const;
};

enum class TrajectoryType { kPaper, kSetpoint, kHelix, kFigureEight };

/// Desired trajectory. `paper` is SPEC §3. The others are the project's own:
///  setpoint:     p_d = position
///  helix:        p_d = position + (r cos ωt, r sin ωt, v_z t)
///  figure_eight: p_d = position + (r sin ωt, (r/2) sin 2ωt, 0)   (lemniscate of Gerono)
/// ψ_d = yaw for every type (the paper uses ψ_d = 0, the default).
struct TrajectorySpec {
  TrajectoryType type = TrajectoryType::kPaper;
  Vec3 position{0.0, 0.0, 0.0};  ///< set-point, or centre of the helix / figure eight [m]
  double yaw = 0.0;              ///< ψ_d [rad]
  double radius = 1.0;           ///< r [m], > 0 (helix, figure_eight)
  double angular_rate = 0.5;     ///< ω [rad/s], ≠ 0 (helix, figure_eight)
  double climb_rate = 0.0;       ///< v_z [m/s] (helix)
  void Validate(const std::string& prefix = "trajectory") const;
};

/// Initial closed-loop state. Plant state zero and ϑ̂(0) = θ̂(0) = 0 is the paper's (Section IV).
struct InitialState {
  Vec3 position{0, 0, 0};      ///< [m]
  Vec3 velocity{0, 0, 0};      ///< [m/s]
  Vec3 attitude{0, 0, 0};      ///< (φ, θ, ψ) [rad], |φ|, |θ| < divergence angle
  Vec3 body_rates{0, 0, 0};    ///< (p, q, r) [rad/s]
  Vec3 vartheta_hat{0, 0, 0};  ///< position NN estimates ϑ̂(0), ≥ 0
  Vec3 theta_hat{0, 0, 0};     ///< attitude NN estimates θ̂(0), ≥ 0
  void Validate(const std::string& prefix = "initial") const;
};

struct SimOptions {
  double t_start = 0.0;                ///< t_0 [s]
  double t_end = 50.0;                 ///< [s], > t_start, (t_end − t_start)/dt a whole number
  double dt = 1e-3;                    ///< RK4 step [s], > 0
  double record_interval = 0.01;       ///< [s], a whole multiple of dt
  double max_position_error = 100.0;   ///< divergence when ‖ξ1‖ exceeds this [m], > 0
  double divergence_angle_deg = 89.0;  ///< divergence when |φ| or |θ| reaches this [deg], in (0, 90)
  void Validate(const std::string& prefix = "simulation") const;

  long long steps() const;            ///< number of RK4 steps from t_start to t_end
  long long record_every() const;     ///< steps between recorded samples
};

/// Random disturbances and measurement noise (off by default). Every process is drawn once per RK4
/// step and held over its four stages, from the stream Rng(seed, instance stream), so a run is a
/// pure function of its scenario and stream.
///  - gust force: per axis a stationary first-order Gauss–Markov process (the Dryden shaping filter
///    of first order), g_{k+1} = e^{−dt/τ} g_k + σ sqrt(1 − e^{−2dt/τ}) n_k, g_0 ~ N(0, σ²);
///    added to m v̇ in the world frame.
///  - random body torque: the same process with its own σ, τ, added to J Ω̇.
///  - measurement noise: white, N(0, σ²) per component and step, added to the plant state the
///    controller sees (position, velocity, attitude, body rates); the truth model is integrated
///    from the true state, and the metrics measure the true errors.
struct DisturbanceParams {
  double seed = 1;                 ///< stream seed (a whole number ≥ 0)
  Vec3 gust_sigma{0, 0, 0};        ///< σ of the gust force [N], ≥ 0
  double gust_time_constant = 1.0; ///< τ [s], > 0
  Vec3 torque_sigma{0, 0, 0};      ///< σ of the random body torque [N m], ≥ 0
  double torque_time_constant = 0.1;  ///< τ [s], > 0
  Vec3 noise_position{0, 0, 0};    ///< σ [m], ≥ 0
  Vec3 noise_velocity{0, 0, 0};    ///< σ [m/s], ≥ 0
  Vec3 noise_attitude{0, 0, 0};    ///< σ [rad], ≥ 0
  Vec3 noise_body_rates{0, 0, 0};  ///< σ [rad/s], ≥ 0
  bool any() const;                ///< true when some σ is non-zero
  void Validate(const std::string& prefix = "disturbances") const;
};

struct Scenario {
  std::string name = "paper";
  PlantParams plant;
  Gains gains;       ///< ftbnn gains (SPEC §4)
  PidGains pid;      ///< pid gains (SPEC §7)
  Se3Gains se3;      ///< se3 gains (SPEC §7)
  ControllerOptions controller;
  TrajectorySpec trajectory;
  InitialState initial;
  SimOptions simulation;
  DisturbanceParams disturbances;
  void Validate() const;
};

/// Steps of the controller's zero-order hold (1 when control_rate = 0).
long long ControlEvery(const ControllerOptions& c, const SimOptions& s);

// ---- field lists -------------------------------------------------------------------------------
// A visitor V provides:
//   Field(const char* key, double&), Field(const char* key, Vec3&), Field(const char* key, bool&),
//   Field(const char* key, std::string&), Enum(const char* key, E&, names) and
//   Section(const char* key, F visit_children).
// Enum names are listed once here.

inline constexpr std::array<const char*, 2> kGyroNames{"signed", "paper"};
inline constexpr std::array<const char*, 3> kControllerTypeNames{"ftbnn", "pid", "se3"};
/// The scenario section holding each type's gains: "gains" (ftbnn), "pid", "se3".
inline constexpr std::array<const char*, 3> kGainBlockKeys{"gains", "pid", "se3"};
inline const char* GainBlockKey(ControllerType t) { return kGainBlockKeys[static_cast<int>(t)]; }
inline constexpr std::array<const char*, 2> kSwitchingNames{"component", "norm"};
inline constexpr std::array<const char*, 4> kTrajectoryNames{"paper", "setpoint", "helix",
                                                             "figure_eight"};

template <class V, class P> void VisitPlant(V& v, P& p) {
  v.Field("mass", p.mass);
  v.Field("gravity", p.gravity);
  v.Field("inertia", p.inertia);
  v.Field("rotor_inertia", p.rotor_inertia);
  v.Field("thrust_coefficient", p.thrust_coefficient);
  v.Field("torque_coefficient", p.torque_coefficient);
  v.Field("arm_length", p.arm_length);
  v.Field("drag_coefficient", p.drag_coefficient);
  v.Enum("gyro", p.gyro, kGyroNames);
  v.Field("actuator_limits", p.actuator_limits);
  v.Field("max_rotor_speed", p.max_rotor_speed);
  v.Field("wind_force", p.wind_force);
  v.Field("body_torque", p.body_torque);
}

template <class V, class G> void VisitGains(V& v, G& g) {
  v.Field("rho11", g.rho11);
  v.Field("rho12", g.rho12);
  v.Field("rho21", g.rho21);
  v.Field("rho22", g.rho22);
  v.Field("lambda11", g.lambda11);
  v.Field("lambda12", g.lambda12);
  v.Field("lambda21", g.lambda21);
  v.Field("lambda22", g.lambda22);
  v.Field("beta_att", g.beta_att);
  v.Field("beta_pos", g.beta_pos);
  v.Field("mu", g.mu);
  v.Field("nu", g.nu);
  v.Field("eps1", g.eps1);
  v.Field("eps2", g.eps2);
  v.Field("a", g.a);
  v.Field("a_tilde", g.a_tilde);
}

template <class V, class G> void VisitPidGains(V& v, G& g) {
  v.Field("kp_pos", g.kp_pos);
  v.Field("kd_pos", g.kd_pos);
  v.Field("ki_pos", g.ki_pos);
  v.Field("kp_att", g.kp_att);
  v.Field("kd_att", g.kd_att);
  v.Field("ki_att", g.ki_att);
}

template <class V, class G> void VisitSe3Gains(V& v, G& g) {
  v.Field("kx", g.kx);
  v.Field("kv", g.kv);
  v.Field("kr", g.kr);
  v.Field("komega", g.komega);
}

template <class V, class C> void VisitController(V& v, C& c) {
  v.Enum("type", c.type, kControllerTypeNames);
  v.Field("network", c.network);
  v.Enum("switching", c.switching, kSwitchingNames);
  v.Field("safeguard", c.safeguard);
  v.Field("kappa", c.kappa);
  v.Field("tilt_max", c.tilt_max);
  v.Field("filter_bandwidth", c.filter_bandwidth);
  v.Field("control_rate", c.control_rate);
}

template <class V, class T> void VisitTrajectory(V& v, T& t) {
  v.Enum("type", t.type, kTrajectoryNames);
  v.Field("position", t.position);
  v.Field("yaw", t.yaw);
  v.Field("radius", t.radius);
  v.Field("angular_rate", t.angular_rate);
  v.Field("climb_rate", t.climb_rate);
}

template <class V, class I> void VisitInitial(V& v, I& i) {
  v.Field("position", i.position);
  v.Field("velocity", i.velocity);
  v.Field("attitude", i.attitude);
  v.Field("body_rates", i.body_rates);
  v.Field("vartheta_hat", i.vartheta_hat);
  v.Field("theta_hat", i.theta_hat);
}

template <class V, class S> void VisitSim(V& v, S& s) {
  v.Field("t_start", s.t_start);
  v.Field("t_end", s.t_end);
  v.Field("dt", s.dt);
  v.Field("record_interval", s.record_interval);
  v.Field("max_position_error", s.max_position_error);
  v.Field("divergence_angle_deg", s.divergence_angle_deg);
}

template <class V, class D> void VisitDisturbances(V& v, D& d) {
  v.Field("seed", d.seed);
  v.Field("gust_sigma", d.gust_sigma);
  v.Field("gust_time_constant", d.gust_time_constant);
  v.Field("torque_sigma", d.torque_sigma);
  v.Field("torque_time_constant", d.torque_time_constant);
  v.Field("noise_position", d.noise_position);
  v.Field("noise_velocity", d.noise_velocity);
  v.Field("noise_attitude", d.noise_attitude);
  v.Field("noise_body_rates", d.noise_body_rates);
}

template <class V, class S> void VisitScenario(V& v, S& s) {
  v.Field("name", s.name);
  v.Section("plant", [&](V& c) { VisitPlant(c, s.plant); });
  v.Section("gains", [&](V& c) { VisitGains(c, s.gains); });
  v.Section("pid", [&](V& c) { VisitPidGains(c, s.pid); });
  v.Section("se3", [&](V& c) { VisitSe3Gains(c, s.se3); });
  v.Section("controller", [&](V& c) { VisitController(c, s.controller); });
  v.Section("trajectory", [&](V& c) { VisitTrajectory(c, s.trajectory); });
  v.Section("initial", [&](V& c) { VisitInitial(c, s.initial); });
  v.Section("simulation", [&](V& c) { VisitSim(c, s.simulation); });
  v.Section("disturbances", [&](V& c) { VisitDisturbances(c, s.disturbances); });
}

}  // namespace ftq
