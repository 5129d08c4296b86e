// Pieces every binding of the Python module shares: JSON to Python, the Record result type, CSV
// cells to numpy columns, and running library calls with the GIL released and Ctrl-C honoured.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "ftq/format.h"
#include "ftq/params.h"
#include "ftq/scenario_io.h"
#include "ftq/simulate.h"

namespace ftq::py_support {

namespace py = pybind11;

/// nlohmann::json → dict/list/float/int/bool/str/None. Numbers keep every bit (doubles are
/// copied, not printed), keys keep report.json's order.
py::object ToPython(const nlohmann::json& j);

/// A result: the fields of a report.json (or summary.json) as attributes and items, plus extras
/// that have no JSON form (numpy arrays, Scenario objects). to_dict() gives the report itself.
struct Record {
  py::dict fields;
  py::dict extras;
};
void RegisterRecord(py::module_& m);
Record MakeRecord(const nlohmann::json& fields);

/// Hands every row of a table to `row`, in order (e.g. by reading a RecordFile in blocks).
using RowSource = std::function<void(const std::function<void(const std::vector<CsvCell>&)>& row)>;
/// Columns of a table (a samples.csv) as numpy arrays by header name, filled from the cells directly:
/// int64 when every cell is written as a whole number, float64 with NaN for the empty cells when
/// every other cell is a number, str otherwise — the types and values the CSV text gives a reader
/// (test_studies.py holds them to samples.csv). `rows` runs twice: to choose each column's type,
/// then to fill it, so nothing per row is held but the arrays. A column holds numbers or texts,
/// never both (std::logic_error).
py::dict TableColumns(const std::vector<std::string>& header, const RowSource& rows);
std::vector<std::string> SplitHeader(const std::string& header);

/// A recording as a numpy structured array with the columns of trajectory.csv (t, x, ..., U4).
py::object TrajectoryArray(const Recording& rec);

/// Thrown by a progress hook inside a library call when the cancel flag is set.
struct Cancelled {};

/// Cancel flag of one long call, and the Python exception that raised it (KeyboardInterrupt from
/// the signal watcher, or what a callback raised).
class Cancellation {
 public:
  std::atomic<bool> flag{false};
  /// With the GIL held: keeps the current Python error (the first one) and raises the flag.
  void CaptureError();
  /// With the GIL held: re-raises the kept error, if any.
  void RethrowError();
  ~Cancellation();

 private:
  PyObject *type_ = nullptr, *value_ = nullptr, *traceback_ = nullptr;
};

/// Runs `work()` on a worker thread with the GIL released while this (the calling) thread polls
/// PyErr_CheckSignals every 50 ms: a Ctrl-C raises `cancel.flag`, which the work checks between
/// blocks or chunks, and once the work has returned the KeyboardInterrupt is raised here. Work
/// that calls back into Python takes the GIL itself (py::gil_scoped_acquire).
template <class F>
auto RunReleased(Cancellation& cancel, F&& work) -> std::invoke_result_t<F&> {
  using R = std::invoke_result_t<F&>;
  std::optional<R> out;
  std::exception_ptr error;
  {
    py::gil_scoped_release nogil;
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    std::thread worker([&] {
      try {
        out.emplace(work());
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(m);
      done = true;
      cv.notify_one();
    });
    std::unique_lock<std::mutex> lock(m);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) cancel.CaptureError();
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  cancel.RethrowError();
  if (error) std::rethrow_exception(error);
  return std::move(*out);
}

/// A scenario argument: a Scenario, a path (str or os.PathLike), or None (→ `fallback(path, set)`
/// with an empty path); `set` are --set overrides applied on top.
using ScenarioLoader = std::function<Scenario(const std::string& path, const std::vector<std::string>& set,
                                              const ScenarioCheck& check)>;
Scenario ResolveScenario(const py::object& scenario, const std::vector<std::string>& set,
                         const ScenarioLoader& load, const ScenarioCheck& check = {});
/// The path a scenario argument names ("" for None or a Scenario object).
std::string ScenarioPath(const py::object& scenario);

/// The scenario file a replay command names: the path given, "" for the built-in scenario (None),
/// and NAME.yaml for a Scenario object (write it with to_yaml()).
std::string ReplayScenarioFile(const py::object& scenario);

/// Assignments from a str ("gains.mu=1.05"), a dict ({"gains.mu": 1.05}) or a sequence of str.
std::vector<std::string> Assignments(const py::handle& spec);

}  // namespace ftq::py_support
