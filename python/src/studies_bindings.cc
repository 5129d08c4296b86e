// bound, verify, montecarlo and tune: the commands' options, their report.json as a Record.
#include <chrono>

#include "bindings.h"
#include "ftq/fixed_time_bound.h"
#include "ftq/limits.h"
#include "ftq/scenario_io.h"
#include "ftq/output_files.h"
#include "ftq/record_store.h"
#include "ftq/tuning/report.h"
#include "ftq/tuning/tuner.h"
#include "ftq/tuning/tuning_spec.h"
#include "ftq/verify/bound_report.h"
#include "ftq/verify/robustness_study.h"
#include "ftq/verify/run.h"
#include "ftq/verify/study.h"
#include "ftq/yaml_fields.h"
#include "support.h"

namespace ftq::py_support {
namespace {

py::object Bound(const py::object& scenario, const py::object& set, double eta) {
  const std::vector<std::string> overrides = Assignments(set);
  const FixedTimeBounds b = verify::ScenarioBounds(
      [&](const ScenarioCheck& check) { return ResolveScenario(scenario, overrides, LoadScenario, check); }, eta);
  return py::cast(MakeRecord(verify::FixedTimeBoundsToJson(b)));
}

template <class T>
std::optional<T> Opt(const py::object& o) {
  if (o.is_none()) return std::nullopt;
  return o.cast<T>();
}

py::object Verify(const py::object& scenario, const py::object& config, const py::object& options,
                  const py::object& set, const py::object& samples, const py::object& seed,
                  const py::object& shells, const py::object& mode, const py::object& position_tol,
                  const py::object& attitude_tol, const py::object& confidence, const py::object& falsify,
                  const py::object& lyapunov_runs, const py::object& threads, const py::object& bound,
                  bool per_sample) {
  verify::VerifyFlags flags;
  flags.samples = Opt<long long>(samples);
  flags.seed = Opt<long long>(seed);
  flags.shells = Opt<int>(shells);
  flags.mode = Opt<std::string>(mode);
  flags.position_tol = Opt<double>(position_tol);
  flags.attitude_tol = Opt<double>(attitude_tol);
  flags.confidence = Opt<double>(confidence);
  flags.falsify = Opt<int>(falsify);
  flags.lyapunov_runs = Opt<int>(lyapunov_runs);
  flags.threads = Opt<int>(threads);
  flags.bound = Opt<std::string>(bound);
  const Scenario s = ResolveScenario(scenario, Assignments(set),
                                     [](const std::string& path, const std::vector<std::string>& o,
                                        const ScenarioCheck&) { return verify::LoadVerifyScenario(path, o); });
  const verify::VerifyProblem p = verify::MakeVerifyProblem(s, ScenarioPath(config), Assignments(options), flags,
                                                            ReplayScenarioFile(scenario), Assignments(set));

  // The outcomes stream into an anonymous temporary file, as the command's into its checkpoint:
  // the reductions read them back in blocks, so memory does not grow with the samples.
  RecordFile<verify::SampleOutcome> outcomes;
  Cancellation cancel;
  struct Out {
    verify::Verification v;
    double monte_carlo_s = 0;
  };
  Out out = RunReleased(cancel, [&] {
    Out r;
    const auto t0 = std::chrono::steady_clock::now();
    verify::StreamSettlingStudy(
        p, 0, p.options.samples, [&](const verify::SampleOutcome& o) { outcomes.Append(o); },
        [&](long long, long long) {
          if (cancel.flag.load()) throw Cancelled{};
        });
    outcomes.Close();
    r.monte_carlo_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.v = verify::CompleteVerification(p, outcomes);
    return r;
  });
  Record rec = MakeRecord(out.v.report);
  if (per_sample) {
    rec.extras["per_sample"] = TableColumns(SplitHeader(verify::SamplesCsvHeader()), [&](const auto& row) {
      outcomes.ForEach([&](long long, const verify::SampleOutcome& o) { row(verify::SamplesCsvRow(p, o)); });
    });
  }
  rec.extras["worst_scenario"] =
      out.v.worst ? py::cast(verify::ReplayScenario(p, *out.v.worst)) : py::object(py::none());
  verify::Timing timing;
  timing.threads = p.options.threads;
  timing.monte_carlo_s = out.monte_carlo_s;
  timing.falsification_s = out.v.falsification_s;
  timing.lyapunov_s = out.v.lyapunov_s;
  rec.extras["timing"] = py::cast(MakeRecord(verify::TimingToJson(timing)));
  return py::cast(std::move(rec));
}

py::object Montecarlo(const py::object& scenario, const py::object& study_path, const py::object& set,
                      const py::object& samples, const py::object& seed, int threads, bool per_sample) {
  const std::vector<std::string> overrides = Assignments(set);
  Scenario s = ResolveScenario(scenario, overrides, LoadScenario);
  const std::string study_file = ScenarioPath(study_path);
  robustness::Study study =
      robustness::LoadStudy(study_file, s, robustness::StudyFlags(Opt<long long>(samples), Opt<long long>(seed)));
  RequireStudySize(static_cast<double>(study.samples), static_cast<double>(s.simulation.steps()));
  const std::string scenario_file = ReplayScenarioFile(scenario);
  const robustness::Sampler sampler(std::move(s), std::move(study));
  // The results stream into an anonymous temporary file, as the command's into its checkpoint:
  // the reductions read them back in blocks, so memory does not grow with the samples.
  RecordFile<InstanceResult> results;
  Cancellation cancel;
  const nlohmann::json report = RunReleased(cancel, [&] {
    robustness::RunOptions opts;
    opts.threads = threads;
    opts.progress = [&](long long) {
      if (cancel.flag.load()) throw Cancelled{};
    };
    robustness::StreamSamples(sampler, 0, sampler.study().samples, opts,
                              [&](long long, const InstanceResult& r) { results.Append(r); });
    results.Close();
    const robustness::Summary summary = robustness::Summarize(sampler, results);
    return robustness::ReportJson(sampler, results, summary,
                                  robustness::ReplayPrefix(scenario_file, study_file, sampler.study().seed, overrides));
  });
  Record rec = MakeRecord(report);
  if (per_sample) {
    rec.extras["per_sample"] = TableColumns(robustness::SamplesCsvHeader(sampler), [&](const auto& row) {
      results.ForEach([&](long long i, const InstanceResult& r) { row(robustness::SamplesCsvRow(sampler, i, r)); });
    });
  }
  return py::cast(std::move(rec));
}

py::object Tune(const py::object& tuning_path, const py::object& out, const py::object& scenario,
                const py::object& set, const py::object& tuning_set, bool resume, int threads,
                const py::object& callback) {
  const Scenario base = ResolveScenario(scenario, Assignments(set), LoadScenario);
  const std::string tuning_file = ScenarioPath(tuning_path);
  const tuning::TuningSpec spec = tuning::LoadTuning(tuning_file, Assignments(tuning_set));
  Cancellation cancel;
  tuning::TuneOptions options;
  options.out_dir = ScenarioPath(out);
  options.resume = resume;
  options.threads = threads;
  options.interrupt = &cancel.flag;
  if (!callback.is_none()) {
    options.on_progress = [&](const tuning::TuneProgress& p) {
      if (cancel.flag.load()) return;
      py::gil_scoped_acquire gil;
      try {
        nlohmann::json j{{"objective_calls", p.objective_calls}, {"budget", p.budget},
                         {"evaluations", p.evaluations},         {"best_cost", p.best_cost},
                         {"cost", p.cost},                       {"elapsed_s", p.elapsed_s},
                         {"stage", p.stage}};
        const py::object answer = callback(MakeRecord(j));
        if (!answer.is_none() && !answer.cast<bool>()) cancel.flag.store(true);
      } catch (py::error_already_set& e) {
        e.restore();
        cancel.CaptureError();
      }
    };
  }
  const tuning::TuneResult r = RunReleased(cancel, [&] { return tuning::Tune(base, spec, options); });
  // best.yaml as the command writes it: the replay of every best_instances record flies its gains
  const std::string best_yaml = (std::filesystem::path(options.out_dir) / "best.yaml").string();
  WriteFileAtomically(best_yaml, tuning::BestYaml(base, r, tuning_file));
  Record rec = MakeRecord(RunReleased(cancel, [&] {
    return tuning::TuneReportWithInstances(base, spec, r, ScenarioPath(scenario), best_yaml, Assignments(tuning_set),
                                           threads);
  }));
  rec.extras["best_scenario"] = py::cast(tuning::TunedScenario(base, r));
  rec.extras["timing"] = py::cast(MakeRecord(tuning::TuneRunJson(r)));
  return py::cast(std::move(rec));
}

}  // namespace

void RegisterStudies(py::module_& m) {
  m.def("bound", &Bound, py::arg("scenario") = py::none(), py::kw_only(), py::arg("set") = py::none(),
        py::arg("eta") = 0.5, R"doc(
T_max of Lemma 4 with every constant, as ``ftquad bound --json``: a Record with ``attitude`` and
``position`` (a_mu, a_nu, c0, d0, rho_h, rho_l, rho_h_tilde, T_max, eta). Invalid gains raise
ConfigError/ValueError with the command's message.
)doc");

  m.def("verify", &Verify, py::arg("scenario") = py::none(), py::kw_only(), py::arg("config") = py::none(),
        py::arg("options") = py::none(), py::arg("set") = py::none(), py::arg("samples") = py::none(),
        py::arg("seed") = py::none(), py::arg("shells") = py::none(), py::arg("mode") = py::none(),
        py::arg("position_tol") = py::none(), py::arg("attitude_tol") = py::none(),
        py::arg("confidence") = py::none(), py::arg("falsify") = py::none(),
        py::arg("lyapunov_runs") = py::none(), py::arg("threads") = py::none(), py::arg("bound") = py::none(),
        py::arg("per_sample") = true, R"doc(
Monte-Carlo verification of the fixed-time claim, as ``ftquad verify`` (docs/verify-reference.md).

``scenario``: a Scenario, a path, or None (regulation to the origin for 20 s); ``config``: the
verify options file; ``options``: ``--option`` overrides; ``set``: ``--set`` overrides; the other
keywords are the command's flags (``position_tol`` is ``--position-tol``, ...).

Returns a Record with the fields of report.json, plus ``per_sample`` (the columns of samples.csv as
numpy arrays: int64 for whole numbers, float64 with NaN for empty cells, str otherwise; absent with
``per_sample=False``), ``worst_scenario`` (the Scenario of worst_scenario.yaml, or None) and
``timing`` (run.json). The outcomes stream through an anonymous temporary file (TMPDIR), as the
command's through its checkpoint: memory does not grow with ``samples`` beyond a few numbers per
sample (and the columns, with ``per_sample=True``).
Releases the GIL; Ctrl-C stops it between chunks of samples.
)doc");

  m.def("montecarlo", &Montecarlo, py::arg("scenario") = py::none(), py::kw_only(), py::arg("study"),
        py::arg("set") = py::none(), py::arg("samples") = py::none(), py::arg("seed") = py::none(),
        py::arg("threads") = 0, py::arg("per_sample") = true, R"doc(
A robustness study, as ``ftquad montecarlo`` (docs/montecarlo-reference.md): ``study`` is the
study file, ``samples``/``seed`` override its values. Returns a Record with the fields of
report.json plus ``per_sample`` (the columns of samples.csv as numpy arrays, as for verify; absent
with ``per_sample=False``). The results stream through an anonymous temporary file (TMPDIR), as the
command's through its checkpoint, so memory does not grow with the samples beyond a few numbers
per sample (and the columns, with ``per_sample=True``). The replay lines of the
report name the scenario file; for a Scenario object they name NAME.yaml (write it with
``s.to_yaml()``), as those of simulate and verify do. Releases the GIL; Ctrl-C stops it between chunks.
)doc");

  m.def("tune", &Tune, py::arg("tuning"), py::kw_only(), py::arg("out"), py::arg("scenario") = py::none(),
        py::arg("set") = py::none(), py::arg("tuning_set") = py::none(), py::arg("resume") = false,
        py::arg("threads") = 0, py::arg("callback") = py::none(), R"doc(
Tunes the gains, as ``ftquad tune`` (docs/tuning-reference.md). ``out`` is the run directory
(history.csv, the journal, is written there as it goes; ``resume=True`` continues it);
``tuning_set`` are ``--tuning-set`` overrides.

``callback(progress)`` (optional) is called after every objective evaluation with a Record:
``objective_calls``, ``budget``, ``evaluations``, ``cost`` (of this evaluation), ``best_cost``,
``elapsed_s``, ``stage``. Returning False stops the run like Ctrl-C (best so far,
``interrupted`` true) at its next stopping point: the next objective call (a DIRECT stage first
journals the points of its batch already simulated); an exception it raises stops the run the
same way and is re-raised.

Writes ``out/best.yaml`` as the command does (the replay of every ``best_instances`` record flies
it). Returns a Record with the fields of report.json plus ``best_scenario`` (what best.yaml holds)
and ``timing`` (run.json).
Releases the GIL while it simulates.
)doc");
}

}  // namespace ftq::py_support
