#include "ftq/tuning/journal.h"

#include "ftq/format.h"

#include <algorithm>
#include <charconv>
#include <iterator>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ftq::tuning {
namespace {

constexpr const char* kHistoryFile = "history.csv";
constexpr const char* kResidualFile = "residuals.bin";
/// Columns before the parameters.
constexpr const char* kLeadingColumns[] = {"evaluation", "stage",   "elapsed_s",          "cost",
                                           "status",     "diverged", "first_divergence_s", "t_max_s"};
constexpr int kLeading = 8;

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool ParseNumber(const std::string& s, double& out) {
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

/// One row of history.csv; `where` is "file:line" for the messages.
JournalEntry ParseRow(const std::vector<std::string>& cells, const std::vector<std::string>& names,
                      const std::string& where) {
  const auto number = [&](const std::string& cell, const std::string& column) {
    double v = 0;
    if (!ParseNumber(cell, v)) throw std::runtime_error(where + ": " + column + " = '" + cell + "' is not a number");
    return v;
  };
  const auto leading = [&](int i) { return number(cells[i], kLeadingColumns[i]); };
  JournalEntry e;
  e.evaluation = static_cast<long long>(leading(0));
  e.stage = cells[1];
  e.elapsed_s = leading(2);
  e.result.cost = leading(3);
  e.result.diverged = static_cast<int>(leading(5));
  e.result.first_divergence_s = leading(6);
  e.result.t_max_s = leading(7);
  const auto status = std::find(kCandidateStatusNames.begin(), kCandidateStatusNames.end(), cells[4]);
  if (status == kCandidateStatusNames.end()) {
    throw std::runtime_error(where + ": unknown status '" + cells[4] + "'");
  }
  e.result.status = static_cast<CandidateStatus>(status - kCandidateStatusNames.begin());
  for (size_t p = 0; p < names.size(); ++p) {
    const std::string& cell = cells[kLeading + p];
    e.values.push_back(number(cell, names[p]));
    e.key += (p ? "," : "") + cell;
  }
  for (int k = 0; k < kMetricCount; ++k) {
    const std::string& cell = cells[kLeading + names.size() + k];
    if (cell.empty()) {  // a mean with no value (a settling time some instance did not reach)
      e.result.mean_missing[k] = true;
      continue;
    }
    e.result.mean_metrics[k] = number(cell, std::string("mean_") + MetricTable()[k].name);
  }
  return e;
}

}  // namespace

std::string RoundTrip(double x) { return FormatRoundTrip(x); }

std::string Journal::Key(const std::vector<double>& values) {
  std::string key;
  for (size_t i = 0; i < values.size(); ++i) key.append(i ? "," : "").append(RoundTrip(values[i]));
  return key;
}

std::string Journal::Header() const {
  std::string h = kLeadingColumns[0];
  for (int i = 1; i < kLeading; ++i) h += std::string(",") + kLeadingColumns[i];
  for (const auto& n : names_) h += "," + n;
  for (const MetricDef& m : MetricTable()) h += std::string(",mean_") + m.name;
  return h;
}

Journal::Journal(const std::filesystem::path& dir, const std::vector<std::string>& names, bool resume)
    : path_(dir / kHistoryFile), residual_path_(dir / kResidualFile), names_(names) {
  const bool exists = std::filesystem::exists(path_);
  if (exists && !resume) {
    throw std::runtime_error(path_.string() +
                             " exists: pass --resume to continue that run, or choose another --out");
  }
  if (resume && exists) {
    ReadHistory();
    ReadResiduals();
    out_ = std::make_unique<AppendFile>(path_, /*truncate=*/false);
  } else {
    out_ = std::make_unique<AppendFile>(path_, /*truncate=*/true);
    out_->Line(Header());
    out_->Flush();
    std::filesystem::remove(residual_path_);
  }
  residual_out_ = std::make_unique<AppendFile>(residual_path_, /*truncate=*/false);
}

void Journal::ReadHistory() {
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path_.string());
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  // A run killed while writing leaves a last line without its newline: drop it (that evaluation
  // is the one in flight) and cut the file back to the last complete row.
  const size_t complete = text.rfind('\n');
  if (complete == std::string::npos) {
    throw std::runtime_error(path_.string() + ": no header line; not a tuning journal");
  }
  if (complete + 1 != text.size()) std::filesystem::resize_file(path_, complete + 1);
  std::stringstream lines(text.substr(0, complete + 1));
  std::string line;
  std::getline(lines, line);
  if (line != Header()) {
    throw std::runtime_error(path_.string() + ":1: columns differ from this tuning file's (" + line +
                             " vs " + Header() + "): cannot resume; choose another --out");
  }
  const size_t n_cols = kLeading + names_.size() + kMetricCount;
  long long line_no = 1;
  while (std::getline(lines, line)) {
    ++line_no;
    const std::string where = path_.string() + ":" + std::to_string(line_no);
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != n_cols) {
      throw std::runtime_error(where + ": expected " + std::to_string(n_cols) + " cells, found " +
                               std::to_string(cells.size()));
    }
    JournalEntry e = ParseRow(cells, names_, where);
    index_.emplace(e.key, entries_.size());
    elapsed_offset_ = e.elapsed_s;
    entries_.push_back(std::move(e));
  }
}

void Journal::ReadResiduals() {
  std::ifstream in(residual_path_, std::ios::binary);
  if (!in) return;
  const std::uintmax_t size = std::filesystem::file_size(residual_path_);
  std::streamoff good = 0;
  // A length is trusted only when the file holds that many bytes after it (a record cut short by a
  // kill is the last one and is dropped below); a length beyond that inside the file is corruption.
  auto check = [&](std::uint64_t n, std::uint64_t limit, std::uint64_t width, const char* what) {
    const auto at = static_cast<std::uint64_t>(in.tellg());
    if (n > limit) {
      throw std::runtime_error(residual_path_.string() + ": corrupt record at byte " +
                               std::to_string(good) + " (" + what + " " + std::to_string(n) +
                               " exceeds " + std::to_string(limit) + "); remove the file to resume " +
                               "without the stored residuals");
    }
    return at + n * width <= size;  // n * width cannot overflow below the limits
  };
  for (;;) {
    std::uint32_t key_len = 0;
    std::uint64_t count = 0;
    if (!in.read(reinterpret_cast<char*>(&key_len), sizeof key_len)) break;
    if (!check(key_len, kMaxResidualKey, 1, "key length")) break;
    std::string key(key_len, '\0');
    if (!in.read(key.data(), key_len)) break;
    if (!in.read(reinterpret_cast<char*>(&count), sizeof count)) break;
    if (!check(count, kMaxResiduals, sizeof(double), "residual count")) break;
    std::vector<double> r(count);
    if (!in.read(reinterpret_cast<char*>(r.data()), static_cast<std::streamsize>(count * sizeof(double)))) break;
    residuals_[key] = std::move(r);
    good = in.tellg();
  }
  in.close();
  // a record cut short by a kill is dropped
  if (static_cast<std::uintmax_t>(good) != std::filesystem::file_size(residual_path_)) {
    std::filesystem::resize_file(residual_path_, static_cast<std::uintmax_t>(good));
  }
}

const JournalEntry* Journal::Find(const std::string& key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &entries_[it->second];
}

const JournalEntry& Journal::Append(JournalEntry e) {
  e.evaluation = static_cast<long long>(entries_.size()) + 1;
  e.key = Key(e.values);
  e.result.residuals.clear();
  e.result.message.clear();
  std::string line = std::to_string(e.evaluation) + "," + e.stage + "," + RoundTrip(e.elapsed_s) +
                     "," + RoundTrip(e.result.cost) + "," +
                     kCandidateStatusNames[static_cast<int>(e.result.status)] + "," +
                     std::to_string(e.result.diverged) + "," + RoundTrip(e.result.first_divergence_s) +
                     "," + RoundTrip(e.result.t_max_s) + "," + e.key;
  for (int k = 0; k < kMetricCount; ++k) {
    line += ',';
    if (const auto m = e.result.Mean(k)) line += RoundTrip(*m);
  }
  out_->Line(line);
  out_->Flush();
  index_.emplace(e.key, entries_.size());
  entries_.push_back(std::move(e));
  return entries_.back();
}

const std::vector<double>* Journal::FindResiduals(const std::string& key) const {
  const auto it = residuals_.find(key);
  return it == residuals_.end() ? nullptr : &it->second;
}

void Journal::AppendResiduals(const std::string& key, const std::vector<double>& r) {
  const std::uint32_t key_len = static_cast<std::uint32_t>(key.size());
  const std::uint64_t count = r.size();
  residual_out_->Write({reinterpret_cast<const char*>(&key_len), sizeof key_len});
  residual_out_->Write(key);
  residual_out_->Write({reinterpret_cast<const char*>(&count), sizeof count});
  residual_out_->Write({reinterpret_cast<const char*>(r.data()), count * sizeof(double)});
  residual_out_->Flush();
  residuals_[key] = r;
}

}  // namespace ftq::tuning
