// Initial conditions around a scenario's start (issue 5, item 2).
//
// A sample is an offset vector Δ = (Δp, Δv, ΔΘ, ΔΩ) ∈ R^12 added to the scenario's initial plant state.
// It is a pure function of (seed, index), whatever the number of samples, threads or ranks:
//   1. a unit point u ∈ [−1, 1)^12:
//        uniform: u_d = 2 U_d − 1 with U_d the d-th draw of Rng(seed, index);
//        sobol:   point index + 1 of the 12-dimensional Sobol sequence (Joe–Kuo direction numbers,
//                 Boost's sobol engine), randomised by a digital shift (XOR of every coordinate's
//                 64 bits with a mask drawn from Rng(seed, kSobolShiftStream)); point 0 (all zeros
//                 before the shift) is skipped so that the unshifted sequence never repeats the base.
//   2. box mode (shells = 0): Δ_d = u_d h_d, h = the half-widths (position, velocity, attitude,
//      body_rates).
//      shell mode (shells = K > 0): sample i belongs to shell k = i mod K with radius
//      r_k = shell_min (shell_max / shell_min)^(k/(K−1)) (r_0 = shell_min for K = 1); the position
//      offset is Δp = r_k g/‖g‖ with g_d = √2 erf⁻¹(u_d) (a standard normal by inversion, so the
//      direction is uniform on the sphere); the other 9 offsets are drawn from their boxes as in
//      box mode. ‖Δp‖ = r_k exactly, so the sweep tests the fixed-time claim over the initial-error
//      size (set the other half-widths to 0 to vary only the position error).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "ftq/params.h"

namespace ftq::verify {

enum class SampleMode { kUniform, kSobol };
inline constexpr std::array<const char*, 2> kSampleModeNames{"uniform", "sobol"};

inline constexpr int kOffsetDims = 12;  ///< Δp, Δv, ΔΘ, ΔΩ
using OffsetVector = std::array<double, kOffsetDims>;
/// Names of the 12 offsets, the column names of samples.csv.
extern const std::array<const char*, kOffsetDims> kOffsetNames;

/// Rng stream of the Sobol digital shift (sample streams are the sample indices, far below it).
inline constexpr std::uint64_t kSobolShiftStream = 0xFFFFFFFFFFFF0001ULL;

struct SamplingOptions {
  SampleMode mode = SampleMode::kUniform;
  Vec3 position{1.0, 1.0, 1.0};    ///< half-widths of Δp [m], ≥ 0
  Vec3 velocity{0.5, 0.5, 0.5};    ///< half-widths of Δv [m/s], ≥ 0
  Vec3 attitude{0.3, 0.3, 0.3};    ///< half-widths of ΔΘ [rad], ≥ 0; |φ|, |θ| must stay below the
                                   ///< divergence angle (checked against the scenario)
  Vec3 body_rates{0.5, 0.5, 0.5};  ///< half-widths of ΔΩ [rad/s], ≥ 0
  int shells = 0;                  ///< K ≥ 0; 0 = box mode, K > 0 = shell mode
  double shell_min = 0.01;         ///< r_0 [m], > 0
  double shell_max = 100.0;        ///< r_{K−1} [m], ≥ shell_min
  /// Throws FieldError ("sampling.position") naming the field, the value and the rule.
  void Validate(const std::string& prefix = "sampling") const;
  /// The 12 half-widths (h_d above); in shell mode the position entries are shell_max, the box
  /// that contains every shell (the falsifier searches it).
  OffsetVector HalfWidths() const;
};

/// Step 1: the unit point of sample `index`.
OffsetVector UnitSample(const SamplingOptions& options, std::uint64_t seed, std::uint64_t index);
/// Steps 1 and 2: the offsets of sample `index`.
OffsetVector SampleOffsets(const SamplingOptions& options, std::uint64_t seed, std::uint64_t index);
/// Shell of sample `index` (−1 in box mode) and the radius of shell k [m].
int ShellOf(const SamplingOptions& options, std::uint64_t index);
double ShellRadius(const SamplingOptions& options, int shell);

/// base + Δ (ϑ̂(0), θ̂(0) are kept).
InitialState ApplyOffsets(const InitialState& base, const OffsetVector& offsets);
/// Δ of an initial state relative to base (the inverse of ApplyOffsets).
OffsetVector OffsetsBetween(const InitialState& base, const InitialState& state);

}  // namespace ftq::verify
