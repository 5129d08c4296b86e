// Size limits, checked before any allocation or simulation, so that a typo (dt: 1e-300, samples:
// 1e12, a 100 MB file) is an error within a second instead of an hour of computing or a
// std::bad_alloc. Each default is far above a real study; the environment variable named in the
// message raises it for a run that really needs more:
//
//   FTQ_MAX_STEPS            1e8     RK4 steps of one instance, (t_end - t_start)/dt
//   FTQ_MAX_RECORDED_ROWS    5e6     rows of a recorded trajectory (~0.9 GB in memory)
//   FTQ_MAX_SAMPLES          1e8     samples of a verify or montecarlo study
//   FTQ_MAX_INSTANCE_STEPS   1e13    samples x steps of one study (~a month on 2 cores)
//   FTQ_MAX_PLANTS           1e5     plants (instances) of a tuning scenario set
//   FTQ_MAX_INPUT_BYTES      16 MiB  size of a scenario, tuning, study or verify-option file
//
// docs/scenario-reference.md#limits documents them.
#pragma once

#include <string>

namespace ftq {

struct SizeLimit {
  const char* unit;  ///< what is counted, for the message ("steps per instance")
  const char* env;   ///< the environment variable that raises it
  double fallback;   ///< the default
};

inline constexpr SizeLimit kMaxSteps{"steps per instance", "FTQ_MAX_STEPS", 1e8};
inline constexpr SizeLimit kMaxRecordedRows{"recorded rows", "FTQ_MAX_RECORDED_ROWS", 5e6};
inline constexpr SizeLimit kMaxSamples{"samples", "FTQ_MAX_SAMPLES", 1e8};
inline constexpr SizeLimit kMaxInstanceSteps{"instance-steps (samples x steps)",
                                             "FTQ_MAX_INSTANCE_STEPS", 1e13};
inline constexpr SizeLimit kMaxPlants{"plants", "FTQ_MAX_PLANTS", 1e5};
inline constexpr SizeLimit kMaxInputBytes{"bytes", "FTQ_MAX_INPUT_BYTES", 16.0 * 1024 * 1024};

/// The limit in force: the environment variable when it holds a number > 0, else the default.
double LimitValue(const SizeLimit& limit);
/// value <= limit (a NaN or infinity never is).
bool WithinLimit(const SizeLimit& limit, double value);
/// The rule of a message: LimitRule(kMaxSamples, "samples") is
/// "samples <= 100000000 (the limit on samples; set FTQ_MAX_SAMPLES to raise it)".
std::string LimitRule(const SizeLimit& limit, const std::string& quantity);

/// Throws FieldError("samples", ...) when samples x steps exceeds kMaxInstanceSteps: a study that
/// would run for months is a typo until the limit is raised.
void RequireStudySize(double samples, double steps_per_sample);

}  // namespace ftq
