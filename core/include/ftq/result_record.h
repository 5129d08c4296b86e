// One result record: the JSON object of one simulated instance, the same in every output
// (simulate's summary.json, every sample montecarlo and verify print or replay, tune's flights):
//
//   {"status": "ok" | "diverged",
//    "diverged_at": t [s] | null,
//    "cause": stable code (CauseName: "non_finite", "attitude_limit", ...) | null,
//    "cause_text": the sentence (DescribeCause: "roll/pitch reached 89.0 deg") | null,
//    "metrics": MetricsToJson (settling times null when not settled, SPEC §6),
//    "replay": {"command": what rebuilds it alone, "seed": s | null, "index": i | null}}
//
// Front ends add their own fields beside these (a sample's draws, verify's verdicts); none of
// them reuses these names. docs/outputs.md documents the record.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "ftq/json_fields.h"
#include "ftq/simulate.h"

namespace ftq {

/// How to rebuild one instance alone: a command line, and the (seed, index) of a study sample.
struct ReplayRecord {
  std::string command;
  std::optional<std::uint64_t> seed;
  std::optional<long long> index;
};

/// The record of one run (the fields above).
nlohmann::json ResultRecordJson(const InstanceResult& r, const SimOptions& sim, const ReplayRecord& replay);

/// A shell word: as is when it is plain, else in single quotes (for replay commands).
std::string ShellWord(const std::string& s);

}  // namespace ftq
