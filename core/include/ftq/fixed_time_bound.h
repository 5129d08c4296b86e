// The fixed-time bound of Lemma 4 with eqs. (35)–(41), per subsystem (SPEC §5).
//
// For gains (k11, k12, k21, k22) = (ρ11, ρ12, ρ21, ρ22) or (λ11, λ12, λ21, λ22), adaptation gains β
// and n = 3 axes:
//   a_μ = ((2μ−1)/(2μ)) 2^μ (min β)^μ n^(1−μ)
//   c0  = ((2ν−1)/(1+ν)) (1 − 2^(ν(ν−1))),     a_ν = c0 2^ν (min β)^ν
//   ρ_h = min(2^μ k over every component of k11..k22; a_μ),  ρ_l = min(2^ν k ...; a_ν)
//   ρ̃_h = min(n^(1−μ) ρ_h, ρ_h)
//   V̇ ≤ −ρ̃_h V^μ − ρ_l V^ν + C   ⇒   T_max = 1/(η ρ̃_h (μ−1)) + 1/(η ρ_l (1−ν)),  0 < η < 1.
// The paper prints β^(−μ) in ρ_m because its β2 = diag(β⁻¹) is the Lyapunov weight; with β the
// adaptation gain (as in the laws (33), (45)) the exponent is +μ (SPEC §5). The paper's minimum lists
// only k11, k12; (37) shows the step-2 gains enter too (SPEC §5).
//
// The residual set needs C = Σ_j [((2μ−1)/(2μ)) θ_j^(2μ) + d0 θ_j^(2ν)] + (3/2) a + (1/2) a δ̄²,
//   d0 = (1/(1+ν)) (1 − 2^(2ν−1) + ν/(1+ν) + 2^ν (1 − ν²)/(1+ν)),
// with θ_j = ‖W*_j‖² and δ̄ unknown to the controller (estimated offline by the verifier), and is
//   V ≤ min{ (C/((1−η) ρ̃_h))^(1/μ), (C/((1−η) ρ_l))^(1/ν) }.
//
// Two more bounds for the same gains and η (SPEC §5a), reported beside the printed one:
//  - corrected Lemma 4: (41) joins three terms (Z1, Z2, θ̃) into V^μ, and its first line already
//    spent Lemma 6 (n = 3) on the axes, so Lemma 6 is needed twice:
//      ρ̃_h,c = 3^(2(1−μ)) ρ_h      (the printed min(3^(1−μ) ρ_h, ρ_h) applies it once),
//      T_max,c = 1/(η ρ̃_h,c (μ−1)) + 1/(η ρ_l (1−ν)),
//    and C gains the term Σ_j ε^(2ν) k12_j of (22) (per component, |z| < ε:
//    z A(z) + k12 |z|^(2ν) = k12 ε^(2ν) (u^(2ν) − (2−ν) u² + (1−ν) u⁴) ≤ k12 ε^(2ν), u = |z|/ε);
//  - the least upper bound of V̇ ≤ −a V^μ − b V^ν (Aldana-López, Gómez-Gutiérrez et al., IJRNC 2019,
//    doi 10.1002/rnc.4600), with Lemma 4's slack a = η ρ̃_h,c, b = η ρ_l:
//      T* = ∫_0^∞ dV/(a V^μ + b V^ν) = π / ((μ−ν) sin(π m) a^m b^(1−m)),   m = (1−ν)/(μ−ν).
//    (Substitute V^(μ−ν) = (b/a) x: the integral becomes (1/(μ−ν)) a^(−m) b^(m−1) ∫_0^∞ x^(m−1)/(1+x) dx,
//    and ∫_0^∞ x^(m−1)/(1+x) dx = π/sin(π m) for 0 < m < 1.) T* ≤ T_max,c for every a, b.
#pragma once

#include <array>
#include <string>

#include "ftq/params.h"

namespace ftq {

/// The three bounds of SPEC §5a. Names as in `--bound` and `constraint.bound`.
enum class BoundKind {
  kPrinted,    ///< Lemma 4 as printed (SPEC §5)
  kCorrected,  ///< Lemma 4 with ρ̃_h = 3^(2(1−μ)) ρ_h (SPEC §5a)
  kTight,      ///< T*, the least upper bound of the comparison inequality (SPEC §5a)
};
inline constexpr std::array<const char*, 3> kBoundKindNames{"printed", "corrected", "tight"};
inline constexpr std::array<BoundKind, 3> kBoundKinds{BoundKind::kPrinted, BoundKind::kCorrected,
                                                      BoundKind::kTight};
/// "printed", "corrected", "tight".
const char* BoundKindName(BoundKind k);

/// Every constant of the three bounds for one subsystem. Every field is finite: a bound that would
/// overflow or underflow is an error (ComputeSubsystemBound), never a stored inf, NaN or 0.
struct SubsystemBound {
  // Lemma 4 as printed (SPEC §5)
  double a_mu = 0, a_nu = 0, c0 = 0, d0 = 0;
  double rho_h = 0, rho_l = 0, rho_h_tilde = 0;
  double T_max = 0;  ///< [s]
  double eta = 0.5;  ///< Lemma 4's η used
  // corrected Lemma 4 (SPEC §5a)
  double rho_h_tilde_corrected = 0;  ///< 3^(2(1−μ)) ρ_h
  double T_max_corrected = 0;        ///< [s] 1/(η ρ̃_h,c (μ−1)) + 1/(η ρ_l (1−ν))
  double C_switching = 0;            ///< Σ_j ε^(2ν) k12_j, the term of (22) the printed C omits
  // least upper bound of V̇ ≤ −a V^μ − b V^ν (SPEC §5a)
  double tight_a = 0;  ///< a = η ρ̃_h,c
  double tight_b = 0;  ///< b = η ρ_l
  double tight_m = 0;  ///< m = (1−ν)/(μ−ν), in (0, 1)
  double T_star = 0;   ///< [s] π / ((μ−ν) sin(π m) a^m b^(1−m))

  /// T_max, T_max_corrected or T_star.
  double Time(BoundKind k) const;
  /// ρ̃_h of the comparison inequality the bound rests on (printed: ρ̃_h; corrected, tight: ρ̃_h,c).
  double RhoHTilde(BoundKind k) const;
};

struct FixedTimeBounds {
  SubsystemBound attitude;  ///< gains ρ11..ρ22, β_att
  SubsystemBound position;  ///< gains λ11..λ22, β_pos
};

/// ε is the switching radius of the subsystem's virtual control (ε1 or ε2), used by C_switching.
/// Throws std::invalid_argument ("k12[1] = 0 violates gain > 0") for μ ≤ 1, ν ∉ (0.5, 1), a gain,
/// β or ε ≤ 0, η ∉ (0, 1) or n < 1, and when a constant is not a finite positive number (a gain or
/// β so small or large that a power under- or overflows, e.g. β = 1e-320; what() names the constant
/// and its value). ComputeFixedTimeBounds validates the Gains first, so its messages name the
/// scenario keys (gains.rho12), and names the key that drives an overflow in a FieldError.
SubsystemBound ComputeSubsystemBound(const Vec3& k11, const Vec3& k12, const Vec3& k21,
                                     const Vec3& k22, const Vec3& beta, double mu, double nu,
                                     double epsilon, double eta = 0.5, int n = 3);
FixedTimeBounds ComputeFixedTimeBounds(const Gains& gains, double eta = 0.5);

/// Why a controller has no fixed-time bound, or "" when it has one (SPEC §7): only the ftbnn law
/// with μ > 1 > ν has a T_max; pid, se3 and the linear ablation μ = ν = 1 do not.
/// ComputeFixedTimeBounds throws a FieldError with this text for μ = ν = 1.
std::string NoBoundReason(ControllerType type, const Gains& gains);

/// C of eq. (37) for estimated θ_j (≥ 0) = ‖W*_j‖² (j = 1..3), δ̄ and a (or ã); for the corrected and
/// the tight bound, C + C_switching (SPEC §5a).
double ResidualConstant(const SubsystemBound& b, const Vec3& theta, double delta_bar, double a,
                        double mu, double nu, BoundKind kind = BoundKind::kPrinted);
/// The residual set radius in V: min{(C/((1−η)ρ̃_h))^(1/μ), (C/((1−η)ρ_l))^(1/ν)}, with the ρ̃_h of
/// `kind` (RhoHTilde).
double ResidualRadius(const SubsystemBound& b, double C, double mu, double nu,
                      BoundKind kind = BoundKind::kPrinted);

}  // namespace ftq
