#include "ftq/result_record.h"

#include "ftq/scenario_io.h"

namespace ftq {

nlohmann::json ResultRecordJson(const InstanceResult& r, const SimOptions& sim, const ReplayRecord& replay) {
  const bool div = r.diverged();
  return {{"status", div ? "diverged" : "ok"},
          {"diverged_at", div ? nlohmann::json(r.diverged_at) : nlohmann::json(nullptr)},
          {"cause", div ? nlohmann::json(CauseName(r.cause)) : nlohmann::json(nullptr)},
          {"cause_text", div ? nlohmann::json(DescribeCause(r, sim)) : nlohmann::json(nullptr)},
          {"metrics", MetricsToJson(r.metrics)},
          {"replay",
           {{"command", replay.command}, {"seed", OrNull(replay.seed)}, {"index", OrNull(replay.index)}}}};
}

std::string ShellWord(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of(
                                       "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789-_./=:,+") == std::string::npos;
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace ftq
