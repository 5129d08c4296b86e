// Initial conditions around a scenario's start (issue 5, item 2): the initial-state model of the
// Monte-Carlo engine (ftq/monte_carlo.h documents the draws), under verify's names.
#pragma once

#include "ftq/monte_carlo.h"

namespace ftq::verify {

using SamplingOptions = ftq::InitialStateSampling;
using ftq::ApplyOffsets;
using ftq::kOffsetDims;
using ftq::kOffsetNames;
using ftq::OffsetsBetween;
using ftq::OffsetVector;
using ftq::SampleMode;
using ftq::SampleOffsets;
using ftq::ShellOf;
using ftq::ShellRadius;

/// The unit point of sample `index` alone (its own Rng(seed, index)).
inline OffsetVector UnitSample(const SamplingOptions& s, std::uint64_t seed, std::uint64_t index) {
  Rng rng(seed, index);
  return ftq::UnitSample(s, seed, index, rng);
}

}  // namespace ftq::verify
