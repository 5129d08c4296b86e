#include "ftq/limits.h"

#include <cmath>
#include <cstdlib>

#include "ftq/format.h"
#include "ftq/params.h"

namespace ftq {
namespace {

double LimitValue(const SizeLimit& limit) {
  if (const char* env = std::getenv(limit.env)) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && *end == '\0' && v > 0.0 && std::isfinite(v)) return v;
  }
  return limit.fallback;
}

}  // namespace

bool WithinLimit(const SizeLimit& limit, double value) {
  return std::isfinite(value) && value <= LimitValue(limit);
}

std::string LimitRule(const SizeLimit& limit, const std::string& quantity) {
  return quantity + " <= " + FormatNumber(LimitValue(limit)) + " (the limit on " + limit.unit +
         "; set " + limit.env + " to raise it)";
}

void RequireStudySize(double samples, double steps_per_sample) {
  const double total = samples * steps_per_sample;
  if (WithinLimit(kMaxInstanceSteps, total)) return;
  RequireField(false, "samples", samples,
               LimitRule(kMaxInstanceSteps, "samples x steps") + "; here it is " + FormatNumber(samples) +
                   " x " + FormatNumber(steps_per_sample) + " = " + FormatNumber(total));
}

}  // namespace ftq
