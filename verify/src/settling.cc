#include "ftq/verify/settling.h"

#include <stdexcept>

namespace ftq::verify {

SettlingResult SettlingFromSamples(const std::vector<double>& times, const std::vector<double>& values,
                                   double threshold) {
  if (times.size() != values.size()) {
    throw std::invalid_argument("SettlingFromSamples: " + std::to_string(times.size()) + " times but " +
                                std::to_string(values.size()) + " values");
  }
  SettlingResult r;
  const long long n = static_cast<long long>(values.size());
  if (n == 0) return r;
  long long last_above = -1;
  for (long long k = n - 1; k >= 0; --k) {
    // !(v <= δ) so that a NaN sample counts as outside the tolerance.
    if (!(values[k] <= threshold)) {
      last_above = k;
      break;
    }
  }
  if (last_above == n - 1) return r;  // still outside at the end
  r.settled = true;
  r.time = times[last_above + 1];
  return r;
}

}  // namespace ftq::verify
