// Scenario, simulate and simulate_batch.
#include <tbb/parallel_for.h>

#include <cmath>
#include <map>

#include "bindings.h"
#include "ftq/json_fields.h"
#include "ftq/metric_table.h"
#include "ftq/scenario_io.h"
#include "ftq/yaml_fields.h"
#include "support.h"

namespace ftq::py_support {
namespace {

Scenario Override(const Scenario& s, const std::vector<std::string>& set) {
  return OverrideScenario(s, set, "(scenario " + s.name + ")");
}

/// The value a dotted path names in the scenario's JSON form, or KeyError.
py::object Get(const Scenario& s, const std::string& path) {
  nlohmann::json j = ScenarioToJson(s);
  const nlohmann::json* node = &j;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (!node->is_object() || !node->contains(part)) throw py::key_error(path);
    node = &(*node)[part];
  }
  return ToPython(*node);
}

/// Doubles of a field list (VisitSim, VisitTrajectory), with enums as their index: a key that two
/// scenarios share exactly when they can share a batch (simulation) or a trajectory.
struct Collect {
  std::vector<double> v;
  void Field(const char*, double x) { v.push_back(x); }
  void Field(const char*, const Vec3& x) { v.insert(v.end(), x.begin(), x.end()); }
  template <class E, size_t N>
  void Enum(const char*, E e, const std::array<const char*, N>&) { v.push_back(static_cast<double>(e)); }
};

std::vector<double> SimKey(const Scenario& s) {
  Collect c;
  VisitSim(c, s.simulation);
  c.v.push_back(static_cast<double>(ControlEvery(s.controller, s.simulation)));
  return c.v;
}

std::vector<double> TrajectoryKey(const TrajectorySpec& t) {
  Collect c;
  VisitTrajectory(c, t);
  return c.v;
}

/// Every scenario simulated on the batched path: scenarios that share a simulation section (and
/// controller rate) share one SimulateBatch call; results in input order. Identical to simulating
/// each alone (SimulateBatch does not depend on grouping).
struct BatchRun {
  std::vector<InstanceResult> results;
  std::vector<std::optional<Recording>> recordings;  ///< per scenario, when recorded
};

BatchRun SimulateAll(const std::vector<Scenario>& scenarios, const std::vector<bool>& record,
                     int threads, const std::atomic<bool>* cancel) {
  std::map<std::vector<double>, std::vector<int>> groups;
  for (int i = 0; i < static_cast<int>(scenarios.size()); ++i) groups[SimKey(scenarios[i])].push_back(i);
  BatchRun run;
  run.results.resize(scenarios.size());
  run.recordings.resize(scenarios.size());
  for (const auto& [key, members] : groups) {
    BatchProblem pb;
    pb.simulation = scenarios[members[0]].simulation;
    pb.trajectories.clear();
    std::map<std::vector<double>, int> trajectory_of;
    pb.instances.reserve(members.size());
    for (int i : members) {
      const Scenario& s = scenarios[i];
      Instance in = InstanceFromScenario(s);
      auto [it, added] = trajectory_of.emplace(TrajectoryKey(s.trajectory), static_cast<int>(pb.trajectories.size()));
      if (added) pb.trajectories.push_back(s.trajectory);
      in.trajectory = it->second;
      if (record[i]) pb.record.push_back(static_cast<int>(pb.instances.size()));
      pb.instances.push_back(std::move(in));
    }
    BatchOptions options;
    options.threads = threads;
    options.cancel = cancel;
    BatchResult res = SimulateBatch(pb, options);
    if (cancel != nullptr && cancel->load()) throw Cancelled{};
    for (size_t k = 0; k < members.size(); ++k) run.results[members[k]] = res.instances[k];
    for (Recording& rec : res.recordings) {
      const int i = members[rec.instance];
      rec.instance = i;
      run.recordings[i] = std::move(rec);
    }
  }
  return run;
}

py::object Simulate(const py::object& scenario, const py::object& set, bool record, int threads) {
  const std::vector<std::string> overrides = Assignments(set);
  const Scenario s = ResolveScenario(scenario, overrides, LoadScenario);
  Cancellation cancel;
  const BatchRun run = RunReleased(cancel, [&] { return SimulateAll({s}, {record}, threads, &cancel.flag); });
  Record r = MakeRecord(SimulationSummaryToJson(s, run.results[0], ReplayScenarioFile(scenario), overrides));
  r.extras["trajectory"] = record ? TrajectoryArray(*run.recordings[0]) : py::none();
  r.extras["scenario_object"] = py::cast(s);
  return py::cast(std::move(r));
}

/// Overrides applied to one scenario, in parallel without the GIL; the first failing set (in input
/// order) raises its ConfigError.
std::vector<Scenario> OverrideAll(const Scenario& base, const std::vector<std::vector<std::string>>& sets) {
  std::vector<Scenario> out(sets.size());
  std::vector<std::exception_ptr> errors(sets.size());
  const std::string file = "(scenario " + base.name + ")";
  tbb::parallel_for(size_t{0}, sets.size(), [&](size_t i) {
    try {
      out[i] = OverrideScenario(base, sets[i], file);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  });
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return out;
}

template <class T, class F>
py::array_t<T> Column(const std::vector<InstanceResult>& rs, const std::vector<py::ssize_t>& shape, F f) {
  py::array_t<T> a(shape);
  T* d = a.mutable_data();
  for (size_t i = 0; i < rs.size(); ++i) d[i] = f(rs[i]);
  return a;
}

py::object SimulateBatchPy(const py::object& scenarios, const py::object& overrides, const py::object& grid,
                           const py::object& record, int threads) {
  std::vector<Scenario> list;
  std::vector<py::ssize_t> shape;
  const bool single = py::isinstance<Scenario>(scenarios);
  if (!overrides.is_none() || !grid.is_none()) {
    if (!single) throw py::value_error("overrides= and grid= apply to one Scenario, not to a list");
    if (!overrides.is_none() && !grid.is_none()) throw py::value_error("give overrides= or grid=, not both");
  }
  std::vector<std::vector<std::string>> sets;
  if (!overrides.is_none()) {
    for (const auto& o : overrides) sets.push_back(Assignments(o));
    shape = {static_cast<py::ssize_t>(sets.size())};
  } else if (!grid.is_none()) {
    std::vector<std::pair<std::string, std::vector<std::string>>> axes;
    for (const auto& [k, values] : grid.cast<py::dict>()) {
      std::vector<std::string> cells;
      const std::string key = py::str(k).cast<std::string>();
      for (const auto& v : values) {
        py::dict one;
        one[py::str(key)] = v;
        cells.push_back(Assignments(one)[0]);
      }
      shape.push_back(static_cast<py::ssize_t>(cells.size()));
      axes.emplace_back(key, std::move(cells));
    }
    size_t total = 1;
    for (auto n : shape) total *= static_cast<size_t>(n);
    sets.resize(total);
    for (size_t i = 0; i < total; ++i) {  // C order: the last axis varies fastest
      size_t rest = i;
      std::vector<std::string> set(axes.size());
      for (size_t a = axes.size(); a-- > 0;) {
        set[a] = axes[a].second[rest % axes[a].second.size()];
        rest /= axes[a].second.size();
      }
      sets[i] = std::move(set);
    }
  } else if (single) {
    list = {scenarios.cast<Scenario>()};
    shape = {1};
  } else {
    for (const auto& s : scenarios) list.push_back(s.cast<Scenario>());
    shape = {static_cast<py::ssize_t>(list.size())};
  }
  const Scenario* base = single ? &scenarios.cast<const Scenario&>() : nullptr;
  Cancellation cancel;
  if (base != nullptr && !sets.empty()) {
    list = RunReleased(cancel, [&] { return OverrideAll(*base, sets); });
  }
  std::vector<bool> rec(list.size(), false);
  // record: False, True (all) or a sequence of flat indices
  if (py::isinstance<py::bool_>(record)) {
    rec.assign(list.size(), record.cast<bool>());
  } else {
    for (const auto& i : record) {
      const long long k = i.cast<long long>();
      if (k < 0 || k >= static_cast<long long>(list.size())) {
        throw py::index_error("record index " + std::to_string(k) + " is not an instance");
      }
      rec[k] = true;
    }
  }
  const BatchRun all = RunReleased(cancel, [&] { return SimulateAll(list, rec, threads, &cancel.flag); });

  const auto& rs = all.results;
  Record r;
  r.fields["shape"] = py::tuple(py::cast(shape));
  py::dict metrics;
  // SPEC §6: an error that did not settle has no settling time (null in summary.json, NaN here)
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < kMetricCount; ++k) {
    metrics[MetricTable()[k].name] = Column<double>(rs, shape, [k, nan](const InstanceResult& x) {
      return MetricValue(x.metrics, k).value_or(nan);
    });
  }
  metrics["duration"] = Column<double>(rs, shape, [](const InstanceResult& x) { return x.metrics.duration; });
  metrics["position_settled"] = Column<bool>(rs, shape, [](const InstanceResult& x) { return x.metrics.position_settled; });
  metrics["attitude_settled"] = Column<bool>(rs, shape, [](const InstanceResult& x) { return x.metrics.attitude_settled; });
  r.fields["metrics"] = metrics;
  r.fields["diverged"] = Column<bool>(rs, shape, [](const InstanceResult& x) { return x.diverged(); });
  r.fields["diverged_at"] = Column<double>(rs, shape, [](const InstanceResult& x) {
    return x.diverged() ? x.diverged_at : std::numeric_limits<double>::quiet_NaN();
  });
  py::list status, code, text;
  for (size_t i = 0; i < rs.size(); ++i) {
    status.append(rs[i].diverged() ? "diverged" : "ok");
    code.append(rs[i].diverged() ? CauseName(rs[i].cause) : "");
    text.append(rs[i].diverged() ? DescribeCause(rs[i], list[i].simulation) : "");
  }
  py::object np = py::module_::import("numpy");
  r.fields["status"] = np.attr("array")(status).attr("reshape")(py::cast(shape));
  r.fields["cause"] = np.attr("array")(code).attr("reshape")(py::cast(shape));
  r.fields["cause_text"] = np.attr("array")(text).attr("reshape")(py::cast(shape));
  std::vector<py::ssize_t> state_shape = shape;
  state_shape.push_back(kStateSize);
  py::array_t<double> final_state(state_shape);
  for (size_t i = 0; i < rs.size(); ++i) {
    std::copy(rs[i].final_state.begin(), rs[i].final_state.end(), final_state.mutable_data() + i * kStateSize);
  }
  r.fields["final_state"] = final_state;
  py::list trajectories;
  for (size_t i = 0; i < rs.size(); ++i) {
    trajectories.append(all.recordings[i] ? TrajectoryArray(*all.recordings[i]) : py::none());
  }
  r.fields["trajectories"] = trajectories;
  r.fields["scenarios"] = py::cast(list);
  return py::cast(std::move(r));
}

}  // namespace

void RegisterSimulate(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", R"doc(
A scenario: plant, gains, controller options, trajectory, initial state, simulation and
disturbances, exactly as a scenario file describes them (docs/scenario-reference.md).

Build one with ``Scenario.paper()`` (the built-in paper scenario, what ``ftquad simulate`` runs
without ``--scenario``), ``Scenario.load(path)`` or ``Scenario.from_yaml(text)``; change keys with
``s.override("gains.mu=1.05")`` or ``s.override({"gains.rho11": [20, 21, 22]})`` (the rules and
messages of ``--set``); ``s.to_yaml()`` writes a file ``ftquad simulate --scenario`` reads back to
the same bits. A Scenario is a value: override() returns a new one.
)doc")
      .def_static("paper", &DefaultScenario, "The built-in paper scenario (Section IV, Table 1, safeguard on).")
      .def_static(
          "load",
          [](const py::object& path, const py::object& set) {
            return LoadScenario(ScenarioPath(path), Assignments(set));
          },
          py::arg("path"), py::arg("set") = py::none(),
          "Reads a scenario file; ``set`` are overrides (str, list of str or dict) as with ``--set``. "
          "Raises ConfigError (a ValueError) with the command's message.")
      .def_static(
          "from_yaml",
          [](const std::string& text, const std::string& name, const py::object& set) {
            return ParseScenario(text, name, Assignments(set));
          },
          py::arg("text"), py::arg("name") = "(string)", py::arg("set") = py::none(),
          "Parses scenario YAML; keys it leaves out keep the paper scenario's values. ``name`` "
          "stands for the file in error messages.")
      .def("override", [](const Scenario& s, const py::object& set) { return Override(s, Assignments(set)); },
           py::arg("set"),
           "A copy with ``set`` applied: 'key.path=value' strings (one or a list) or a dict "
           "{path: value}. Same rules and messages as ``--set``.")
      .def("to_yaml", &ScenarioToYaml, "The scenario as a complete YAML file (17 significant digits).")
      .def("to_dict", [](const Scenario& s) { return ToPython(ScenarioToJson(s)); },
           "The scenario as nested dicts (the 'scenario' object of summary.json).")
      .def("__getitem__", &Get, py::arg("path"), "The value of a dotted key: s['gains.mu'].")
      .def_property_readonly("name", [](const Scenario& s) { return s.name; })
      .def("__eq__", [](const Scenario& a, const Scenario& b) { return ScenarioToYaml(a) == ScenarioToYaml(b); })
      .def("__repr__", [](const Scenario& s) { return "Scenario('" + s.name + "')"; })
      .def(py::pickle([](const Scenario& s) { return ScenarioToYaml(s); },
                      [](const std::string& yaml) { return ParseScenario(yaml, "(pickle)"); }));

  m.def("simulate", &Simulate, py::arg("scenario") = py::none(), py::kw_only(), py::arg("set") = py::none(),
        py::arg("record") = true, py::arg("threads") = 0, R"doc(
Simulates one scenario, as ``ftquad simulate``: ``scenario`` is a Scenario, a file path or None
(the built-in paper scenario); ``set`` are ``--set`` overrides.

Returns a Record with the fields of summary.json — ``status`` ("ok" or "diverged"),
``diverged_at`` (s, None unless diverged), ``cause`` (stable code or None), ``cause_text``
(sentence or None), ``metrics``, ``replay``, ``format``, ``final_state``, ``scenario`` — plus
``trajectory``: a numpy structured array with the
columns of trajectory.csv (``r.trajectory["t"]``, ``r.trajectory["x"]``, ...; None with
record=False) and ``scenario_object`` (the Scenario simulated). Releases the GIL; Ctrl-C stops it.
)doc");

  m.def("simulate_batch", &SimulateBatchPy, py::arg("scenarios"), py::kw_only(),
        py::arg("overrides") = py::none(), py::arg("grid") = py::none(), py::arg("record") = false,
        py::arg("threads") = 0, R"doc(
Simulates many scenarios in one batched call (TBB threads, the GIL released, Ctrl-C stops it).

- ``simulate_batch([s1, s2, ...])``: a list of Scenarios, result shape (n,);
- ``simulate_batch(s, overrides=[{"gains.mu": 1.05}, "gains.mu=1.1", ...])``: one scenario under
  n override sets, shape (n,);
- ``simulate_batch(s, grid={"gains.rho11": [...], "gains.lambda11": [...]})``: every combination,
  shape (len1, len2, ...), the last key varying fastest.

Returns a Record: ``shape``; ``metrics`` (name → float array of that shape: every metric of
summary.json, settling times NaN where the error did not settle, ``position_settled`` /
``attitude_settled`` as bool arrays); ``diverged`` (bool), ``diverged_at`` (s, NaN where the run
did not diverge), ``status``, ``cause`` (code), ``cause_text`` (sentence; str arrays, "" where the
run did not diverge); ``final_state`` (shape + (24,): the closed-loop state, plant then controller); ``trajectories`` (flat list, a structured array for each
recorded instance, else None; ``record`` is False, True or a list of flat indices); ``scenarios``
(the flat list simulated). Scenarios with different simulation sections run as separate batches;
results equal simulating each one alone, bit for bit.
)doc");
}

}  // namespace ftq::py_support
