#include "output.h"

#include "ftq/format.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <stdexcept>

namespace ftq::cli {

void EnsureDir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir.string() + ": " + ec.message());
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    if (!out) throw std::runtime_error("error writing " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

void WriteJson(const std::filesystem::path& path, const nlohmann::json& j) {
  WriteText(path, j.dump(2) + "\n");
}

std::string FormatDouble(double x) { return FormatRoundTrip(x); }

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::string& header)
    : out_(path), path_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path.string());
  out_ << header << '\n';
}

void CsvWriter::Row(const double* values, int n) {
  std::string line;
  for (int i = 0; i < n; ++i) {
    if (i) line += ',';
    line += FormatDouble(values[i]);
  }
  out_ << line << '\n';
}

void CsvWriter::Row(const std::vector<std::string>& cells) {
  for (size_t i = 0; i < cells.size(); ++i) out_ << (i ? "," : "") << cells[i];
  out_ << '\n';
}

std::filesystem::path PlotDir() {
  if (const char* env = std::getenv("FTQ_PLOT_DIR")) return env;
  return FTQ_SOURCE_PLOT_DIR;
}

bool RunPlotScript(const std::string& script, const std::vector<std::string>& args) {
  // Debian's interpreter, not the first python3 on PATH (which may lack matplotlib).
  const char* python = std::getenv("FTQ_PYTHON");
  std::string cmd = std::string(python ? python : "/usr/bin/python3") + " '" +
                    (PlotDir() / script).string() + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "warning: figure script " << script << " failed (exit " << rc
              << "); JSON and CSV outputs are complete\n";
    return false;
  }
  return true;
}

Progress::Progress(std::string label, long long total)
    : label_(std::move(label)), total_(total), enabled_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::Update(long long done, const std::string& extra) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200) && done < total_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double left = rate > 0 && total_ > done ? (total_ - done) / rate : 0.0;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "\r%s %lld/%lld  %.1f/s  %.0f s left  %s\033[K", label_.c_str(),
                done, total_, rate, left, extra.c_str());
  std::cerr << buf << std::flush;
}

void Progress::Finish() {
  if (enabled_) std::cerr << '\n';
}

}  // namespace ftq::cli
