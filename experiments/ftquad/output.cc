#include "output.h"

#include "ftq/format.h"
#include "ftq/params.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cerrno>
#include <csignal>
#include <cmath>
#include <fstream>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <stdexcept>

extern char** environ;

namespace ftq::cli {

namespace {
std::vector<std::string>& CommandLineStore() {
  static std::vector<std::string> argv;
  return argv;
}
}  // namespace

void SetCommandLine(int argc, char** argv) { CommandLineStore().assign(argv, argv + argc); }
const std::vector<std::string>& CommandLine() { return CommandLineStore(); }

std::unique_ptr<OutputDir> OpenOutputDir(const std::string& dir, bool force,
                                         std::vector<std::string> outputs, bool resume,
                                         bool can_resume) {
  OutputDir::Options o;
  if (can_resume) o.force_flag = "--resume to continue that run, --force";
  o.force = force;
  o.resume = resume;
  o.outputs = std::move(outputs);
  return std::make_unique<OutputDir>(dir, CommandLine(), std::move(o));
}

void WriteInstanceOutputs(const std::string& dir, bool force, const std::vector<std::string>& inputs,
                          const nlohmann::json& summary, const InstanceResult& r, const Recording& recording,
                          const SimOptions& sim, const std::string& what) {
  const auto out = OpenOutputDir(dir, force, {"summary.json", "trajectory.csv"});
  for (const std::string& input : inputs) out->RecordInput(input);
  out->WriteJson("summary.json", summary);
  CsvWriter csv(*out, "trajectory.csv", kRecordHeader);
  for (const RecordRow& row : recording.rows) csv.Row(row.data(), kRecordColumns);
  csv.Commit();
  out->Finish();
  std::cout << what << ": " << summary["status"].get<std::string>();
  if (r.diverged()) std::cout << " at t = " << r.diverged_at << " s: " << DescribeCause(r, sim);
  std::cout << "\nrms position error " << r.metrics.rms_position << " m, max " << r.metrics.max_position
            << " m\nwrote " << dir << "/summary.json and " << dir << "/trajectory.csv\n";
}

std::atomic<bool>& Interrupted() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void OnSigint(int) { Interrupted().store(true); }
}  // namespace

SigintGuard::SigintGuard() {
  Interrupted().store(false);
  previous_ = std::signal(SIGINT, OnSigint);
}

SigintGuard::~SigintGuard() { std::signal(SIGINT, previous_); }

void AddForceFlag(CLI::App* cmd, bool& force) {
  cmd->add_flag("--force", force,
                "Reuse an --out that holds an earlier run's files: they are removed first");
}

CLI::Validator WholeNumberIn(long long lo, long long hi, const std::string& key) {
  const std::string rule = hi == std::numeric_limits<long long>::max()
                               ? key + " >= " + std::to_string(lo)
                               : std::to_string(lo) + " <= " + key + " <= " + std::to_string(hi);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        long long v = 0;
        const char* end = text.data() + text.size();
        const auto r = std::from_chars(text.data(), end, v);
        if (r.ec == std::errc::result_out_of_range) {
          return Violation(key, text, key + " <= " + std::to_string(std::numeric_limits<long long>::max()) +
                                          " (the range of a whole number)");
        }
        if (r.ec != std::errc() || r.ptr != end) return Violation(key, "'" + text + "'", key + " is a whole number");
        if (v < lo || v > hi) return Violation(key, text, rule);
        return "";
      },
      "", "WholeNumberIn");
}

std::string FormatDouble(double x) { return FormatRoundTrip(x); }

CsvWriter::CsvWriter(OutputDir& dir, const std::string& name, const std::string& header)
    : dir_(dir), file_(dir.Create(name)) {
  file_.Line(header);
}

void CsvWriter::Row(const double* values, int n) {
  line_.clear();
  for (int i = 0; i < n; ++i) {
    if (i) line_ += ',';
    line_ += FormatDouble(values[i]);
  }
  file_.Line(line_);
}

void CsvWriter::Row(const std::vector<std::string>& cells) {
  line_.clear();
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i) line_ += ',';
    line_ += cells[i];
  }
  file_.Line(line_);
}

std::filesystem::path PlotDir() {
  if (const char* env = std::getenv("FTQ_PLOT_DIR")) return env;
  return FTQ_SOURCE_PLOT_DIR;
}

namespace {

/// Runs argv (no shell: paths with quotes or spaces pass as they are); the exit status, or -1.
int Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool IsPng(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  return in.read(sig, 8) && std::string(sig, 8) == "\x89PNG\r\n\x1a\n";
}

}  // namespace

bool RunPlotScript(OutputDir& dir, const std::string& script, const std::vector<std::string>& args,
                   const std::vector<std::string>& figures) {
  // Debian's interpreter, not the first python3 on PATH (which may lack matplotlib).
  const char* python = std::getenv("FTQ_PYTHON");
  // A name ending in .tmp: a killed run's staging directory is cleared by the next --force.
  const std::filesystem::path staging = dir / ".figures.tmp";
  std::error_code ec;
  std::filesystem::remove_all(staging, ec);
  std::filesystem::create_directory(staging, ec);
  if (ec) throw OutputError(staging, "cannot create directory (" + ec.message() + ")");
  std::vector<std::string> cmd{python ? python : "/usr/bin/python3", (PlotDir() / script).string()};
  for (std::string a : args) {
    if (a == "{in}") a = dir.path().string();
    if (a.rfind("{out}", 0) == 0) a = (staging / a.substr(std::min<size_t>(a.size(), 6))).string();
    cmd.push_back(a);
  }
  const int rc = Spawn(cmd);
  std::string missing;
  if (rc == 0) {
    for (const std::string& f : figures) {
      if (!IsPng(staging / f)) missing += (missing.empty() ? "" : ", ") + f;
    }
  }
  if (rc == 0 && missing.empty()) {
    for (const std::string& f : figures) {
      const std::filesystem::path to = dir / f;
      std::filesystem::rename(staging / f, to, ec);
      if (ec) throw OutputError(to, "cannot install figure (" + ec.message() + ")");
      dir.RecordExisting(f);
    }
  }
  std::filesystem::remove_all(staging, ec);
  if (rc != 0 || !missing.empty()) {
    std::cerr << "warning: figure script " << script
              << (rc != 0 ? " failed (exit " + std::to_string(rc) + ")" : " did not write " + missing)
              << "; JSON and CSV outputs are complete\n";
    return false;
  }
  return true;
}

Progress::Progress(std::string label, long long total, long long already)
    : label_(std::move(label)), total_(total), already_(already), tty_(isatty(STDERR_FILENO) != 0),
      interval_s_(tty_ ? 0.2 : 10.0), start_(std::chrono::steady_clock::now()), last_(start_) {
  if (!tty_) {
    if (const char* v = std::getenv("FTQ_PROGRESS_INTERVAL")) {
      char* end = nullptr;
      const double s = std::strtod(v, &end);
      if (end != v && s >= 0.0) interval_s_ = s;
    }
  }
}

void Progress::Update(long long done, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_ && done < total_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? (done - already_) / elapsed : 0.0;
  const double left = rate > 0 && total_ > done ? (total_ - done) / rate : 0.0;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s%s %lld/%lld  %.1f/s  %.0f s left  %s%s", tty_ ? "\r" : "",
                label_.c_str(), done, total_, rate, left, extra.c_str(), tty_ ? "\033[K" : "\n");
  std::cerr << buf << std::flush;
}

void Progress::Finish() {
  if (tty_) std::cerr << '\n';
}

}  // namespace ftq::cli
