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
#pragma once

#include "ftq/params.h"

namespace ftq {

/// Every constant of the bound for one subsystem.
struct SubsystemBound {
  double a_mu = 0, a_nu = 0, c0 = 0, d0 = 0;
  double rho_h = 0, rho_l = 0, rho_h_tilde = 0;
  double T_max = 0;  ///< [s]
  double eta = 0.5;  ///< Lemma 4's η used
};

struct FixedTimeBounds {
  SubsystemBound attitude;  ///< gains ρ11..ρ22, β_att
  SubsystemBound position;  ///< gains λ11..λ22, β_pos
};

/// Throws std::invalid_argument ("k12[1] = 0 violates gain > 0") for μ ≤ 1, ν ∉ (0.5, 1), a gain
/// or β ≤ 0, η ∉ (0, 1) or n < 1. ComputeFixedTimeBounds validates the Gains first, so its messages
/// name the scenario keys (gains.rho12).
SubsystemBound ComputeSubsystemBound(const Vec3& k11, const Vec3& k12, const Vec3& k21,
                                     const Vec3& k22, const Vec3& beta, double mu, double nu,
                                     double eta = 0.5, int n = 3);
FixedTimeBounds ComputeFixedTimeBounds(const Gains& gains, double eta = 0.5);

/// C of eq. (37) for estimated θ_j (≥ 0) = ‖W*_j‖² (j = 1..3), δ̄ and a (or ã).
double ResidualConstant(const SubsystemBound& b, const Vec3& theta, double delta_bar, double a,
                        double mu, double nu);
/// The residual set radius in V: min{(C/((1−η)ρ̃_h))^(1/μ), (C/((1−η)ρ_l))^(1/ν)}.
double ResidualRadius(const SubsystemBound& b, double C, double mu, double nu);

}  // namespace ftq
