// Size limits, checked before any allocation or simulation, so that a typo (dt: 1e-300, samples:
// 1e12, a 100 MB file) is an error within a second instead of an hour of computing or a
// std::bad_alloc. Each default is far above a real study; the environment variable named in the
// message raises it for a run that really needs more. docs/scenario-reference.md#limits documents them.
#pragma once

#include <string>

namespace ftq {

struct SizeLimit {
  const char* unit;  ///< what is counted, for the message ("steps per instance")
  const char* env;   ///< the environment variable that raises it
  double fallback;   ///< the default
};

/// RK4 steps of one instance, (t_end - t_start)/dt.
inline constexpr SizeLimit kMaxSteps{"steps per instance", "FTQ_MAX_STEPS", 1e8};
/// Rows of a recorded trajectory (~0.9 GB in memory).
inline constexpr SizeLimit kMaxRecordedRows{"recorded rows", "FTQ_MAX_RECORDED_ROWS", 5e6};
/// Samples of a verify or montecarlo study.
inline constexpr SizeLimit kMaxSamples{"samples", "FTQ_MAX_SAMPLES", 1e8};
/// Samples x steps of one study (~a month on 2 cores).
inline constexpr SizeLimit kMaxInstanceSteps{"instance-steps (samples x steps)",
                                             "FTQ_MAX_INSTANCE_STEPS", 1e13};
/// Plants (instances) of a tuning scenario set.
inline constexpr SizeLimit kMaxPlants{"plants", "FTQ_MAX_PLANTS", 1e5};
/// Size of a scenario, tuning, study or verify-option file (16 MiB).
inline constexpr SizeLimit kMaxInputBytes{"bytes", "FTQ_MAX_INPUT_BYTES", 16.0 * 1024 * 1024};

/// value <= the limit in force: the environment variable when it holds a number > 0, else the
/// default (a NaN or infinity never is).
bool WithinLimit(const SizeLimit& limit, double value);
/// The rule of a message: LimitRule(kMaxSamples, "samples") is
/// "samples <= 100000000 (the limit on samples; set FTQ_MAX_SAMPLES to raise it)".
std::string LimitRule(const SizeLimit& limit, const std::string& quantity);

/// Throws FieldError("samples", ...) when samples x steps exceeds kMaxInstanceSteps: a study that
/// would run for months is a typo until the limit is raised.
void RequireStudySize(double samples, double steps_per_sample);

}  // namespace ftq
