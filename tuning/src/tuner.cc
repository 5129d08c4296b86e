#include "ftq/tuning/tuner.h"

#include "ftq/output_files.h"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <fstream>
#include <memory>
#include <type_traits>
#include <unordered_map>

#include "ftq/scenario_io.h"
#include "ftq/yaml_fields.h"

namespace ftq::tuning {
namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kSetupFile = "tuning_setup.json";
/// Sub-algorithm tolerance when the tuning file sets no budget for MLSL/AUGLAG's local searches
/// (NLopt would otherwise run each of them to machine precision).
constexpr double kDefaultLocalXtolRel = 1e-4;

/// DIRECT and DIRECT-L choose every point of an iteration (the trisection points of the
/// potentially optimal rectangles) before they see any of its values, so the points after the
/// first unknown one are mostly right without their values; the local and sequential algorithms'
/// next point depends on the last value.
bool Speculates(const std::string& algorithm) {
  return algorithm.rfind("GN_DIRECT", 0) == 0 || algorithm.rfind("GN_ORIG_DIRECT", 0) == 0;
}

/// Ranking of candidates for "best": feasible ones first, then infeasible, then failed ones.
int Rank(const CandidateResult& r) {
  return r.feasible() ? 0 : r.status == CandidateStatus::kInfeasible ? 1 : 2;
}

/// The configuration a resume must match; budgets may be raised between runs.
nlohmann::json SetupFingerprint(const Scenario& base, const TuningSpec& spec) {
  nlohmann::json tuning = TuningToJson(spec);
  tuning["algorithm"].erase("max_time_s");
  for (auto& s : tuning["algorithm"]["stages"]) {
    s.erase("max_evaluations");
    s.erase("max_time_s");
  }
  tuning["refine"].erase("max_iterations");
  return {{"scenario", ScenarioToJson(base)}, {"tuning", tuning}};
}

void CheckSetup(const std::filesystem::path& dir, const nlohmann::json& setup, bool resume) {
  const std::filesystem::path path = dir / kSetupFile;
  if (resume && std::filesystem::exists(path)) {
    std::ifstream in(path);
    nlohmann::json old;
    try {
      in >> old;
    } catch (const std::exception& e) {
      throw std::runtime_error(path.string() + ": unreadable (" + e.what() + ")");
    }
    if (old != setup) {
      throw std::runtime_error(
          "the scenario or tuning file differs from the one this run started with (" +
          path.string() + "); only budgets may change on --resume: choose another --out");
    }
    return;
  }
  WriteFileAtomically(path, setup.dump(2) + "\n");
}

struct Point {
  std::vector<double> u;       ///< unit coordinates the optimiser asked for
  std::vector<double> values;  ///< physical values (ToValues(u), or exact initial values)
};

using NloptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, void (*)(nlopt_opt)>;

/// A rule across the scenario and the tuning file, at the tuning file's line of `key`.
[[noreturn]] void FailAcross(const TuningSpec& spec, const std::string& key, double value,
                             const std::string& rule) {
  const std::string where = spec.file.empty() ? key : WhereInFile(spec.file, key);
  throw ConfigError(where, key, Violation(key, RoundTrip(value), rule));
}

/// The candidate base: every gain block of the scenario. A T_max constraint needs a bound, which
/// only ftbnn with μ > 1 > ν has (SPEC §7).
CandidateGains BaseGains(const Scenario& base, const TuningSpec& spec) {
  const std::string no_bound = NoBoundReason(base.controller.type, base.gains);
  if (spec.constraint.bound_s && !no_bound.empty()) {
    FailAcross(spec, "constraint.t_max", *spec.constraint.bound_s,
               "no constraint (t_max: none) when the controller has no bound: " + no_bound);
  }
  return CandidateGains::Of(base);
}

class Run {
 public:
  Run(const Scenario& base, const TuningSpec& spec, const TuneOptions& options)
      : spec_(spec),
        options_(options),
        space_(spec, BaseGains(base, spec), base.controller.type),
        evaluator_(BuildScenarioSet(base, spec.scenario_set), spec.cost, spec.constraint,
                   options.threads),
        journal_(Open(base, spec, options, space_.names())),
        start_(Clock::now()) {
    budget_ = 1;
    for (const StageSpec& s : spec.algorithm.stages) budget_ += s.max_evaluations;
    if (spec.refine.enabled) budget_ += (spec.refine.max_iterations + 1) * (2LL * space_.size() + 2) + 1;
    result_.parameter_names = space_.names();
    result_.instances = evaluator_.instances();
  }

  TuneResult Execute() {
    const Point initial{space_.initial_unit(), space_.initial_values()};
    current_stage_ = "initial";
    result_.initial = EvaluatePoints({initial}, nullptr).front();
    ++result_.objective_calls;
    Progress(result_.initial.result.cost);
    for (size_t i = 0; i < spec_.algorithm.stages.size() && !stop_; ++i) RunStage(i);
    if (spec_.refine.enabled && !stop_ && space_.size() > 0) RunRefine();

    result_.best = best_;
    result_.best_feasible = best_.result.feasible();
    result_.initial_gains = space_.ToGains(result_.initial.values);
    result_.best_gains = space_.ToGains(best_.values);
    result_.evaluations = static_cast<long long>(journal_.entries().size());
    result_.instance_steps = evaluator_.instance_steps();
    result_.batch_calls = evaluator_.batch_calls();
    result_.simulation_s = evaluator_.simulation_seconds();
    result_.run_s = Seconds();
    result_.elapsed_s = journal_.elapsed_offset() + result_.run_s;
    if (result_.stop_reason.empty()) {
      result_.stop_reason = result_.stages.empty()
                                ? "no stages"
                                : result_.stages.back().algorithm + ": " + result_.stages.back().result;
    }
    return result_;
  }

 private:
  static Journal Open(const Scenario& base, const TuningSpec& spec, const TuneOptions& options,
                      const std::vector<std::string>& names) {
    std::filesystem::create_directories(options.out_dir);
    CheckTuningAgainstScenario(base, spec);
    CheckSetup(options.out_dir, SetupFingerprint(base, spec), options.resume);
    return Journal(options.out_dir, names, options.resume);
  }

  double Seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  Point At(const double* u) const { return {std::vector<double>(u, u + space_.size()), space_.ToValues(u)}; }

  /// Scores points: journal hits are answered from the journal, the others simulated in one
  /// batched call and journaled. With `residuals`, a hit also needs its stored residual vector.
  std::vector<JournalEntry> EvaluatePoints(const std::vector<Point>& points,
                                           std::vector<std::vector<double>>* residuals) {
    std::vector<std::string> keys(points.size());
    std::vector<int> pending;  // index into points, first of each new key
    for (size_t i = 0; i < points.size(); ++i) {
      keys[i] = Journal::Key(points[i].values);
      const bool have_residuals = residuals == nullptr || journal_.FindResiduals(keys[i]) != nullptr;
      if (journal_.Find(keys[i]) != nullptr && have_residuals) {
        ++result_.journal_hits;
      } else if (std::none_of(pending.begin(), pending.end(), [&](int j) { return keys[j] == keys[i]; })) {
        pending.push_back(static_cast<int>(i));
      }
    }
    if (!pending.empty()) {
      std::vector<CandidateGains> gains;
      for (int i : pending) gains.push_back(space_.ToGains(points[i].values));
      std::vector<CandidateResult> scored = evaluator_.Evaluate(gains, residuals ? &spec_.refine : nullptr);
      for (size_t s = 0; s < pending.size(); ++s) {
        const int i = pending[s];
        if (residuals != nullptr) journal_.AppendResiduals(keys[i], scored[s].residuals);
        if (journal_.Find(keys[i]) != nullptr) {
          ++result_.resimulated_for_residuals;  // only for its residuals: the journaled row stays
        } else {
          AppendToJournal(points[i].values, std::move(scored[s]));
        }
      }
    }
    std::vector<JournalEntry> out;  // every point is in the journal now
    for (size_t i = 0; i < points.size(); ++i) {
      out.push_back(*journal_.Find(keys[i]));
      Consider(out[i], points[i].u);
    }
    if (residuals != nullptr) {
      residuals->clear();
      for (const std::string& k : keys) residuals->push_back(*journal_.FindResiduals(k));
    }
    return out;
  }

  /// Appends a freshly simulated point to the journal, in the current stage, and counts it.
  const JournalEntry& AppendToJournal(const std::vector<double>& values, CandidateResult result) {
    JournalEntry e;
    e.stage = current_stage_;
    e.elapsed_s = journal_.elapsed_offset() + Seconds();
    e.values = values;
    e.result = std::move(result);
    ++result_.simulated;
    if (current_summary_ != nullptr) ++current_summary_->simulated;
    return journal_.Append(std::move(e));
  }

  void Consider(const JournalEntry& e, const std::vector<double>& u) {
    const int rank = Rank(e.result), best = Rank(best_.result);
    if (best_.evaluation == 0 || rank < best || (rank == best && e.result.cost < best_.result.cost)) {
      best_ = e;
      best_u_ = u;
    }
  }

  void Progress(double cost) {
    if (!options_.on_progress) return;
    TuneProgress p;
    p.cost = cost;
    p.objective_calls = result_.objective_calls;
    p.budget = budget_;
    p.evaluations = static_cast<long long>(journal_.entries().size());
    p.best_cost = best_.result.cost;
    p.elapsed_s = Seconds();
    p.stage = current_stage_;
    options_.on_progress(p);
  }

  bool ShouldStop() {
    if (stop_) return true;
    if (options_.interrupt != nullptr && options_.interrupt->load()) {
      Interrupted();
    } else if (spec_.algorithm.max_time_s > 0 && Seconds() >= spec_.algorithm.max_time_s) {
      stop_ = true;
      result_.stop_reason = "max_time_s";
    }
    return stop_;
  }

  /// Keeps the exception in flight, to be rethrown after NLopt returns, and stops the stage.
  void Fail() noexcept {
    fatal_ = std::current_exception();
    stop_ = true;
    result_.stop_reason = "error";
    nlopt_force_stop(opt_);
  }

  void Interrupted() {
    stop_ = true;
    result_.interrupted = true;
    result_.stop_reason = "interrupted";
  }

  /// The NLopt objective. Never throws: a journal failure is kept and rethrown after NLopt returns.
  double Objective(const double* u) noexcept {
    if (ShouldStop()) {
      nlopt_force_stop(opt_);
      return last_cost_;
    }
    try {
      last_cost_ = EvaluatePoints({At(u)}, nullptr).front().result.cost;
    } catch (...) {
      Fail();
    }
    ++result_.objective_calls;
    if (current_summary_ != nullptr) ++current_summary_->objective_calls;
    try {
      Progress(last_cost_);
    } catch (...) {
    }
    return last_cost_;
  }

  /// (T_max − bound)/bound ≤ 0 for constraint.method: nlopt.
  double Constraint(const double* u) noexcept {
    try {
      const double bound = *spec_.constraint.bound_s;
      return (evaluator_.Tmax(space_.ToGains(space_.ToValues(u))) - bound) / bound;
    } catch (...) {
      return 1.0;  // invalid gains: infeasible
    }
  }

  /// NLopt's callback for member F of the Run passed as `data`.
  template <double (Run::*F)(const double*)>
  static double Thunk(unsigned, const double* u, double*, void* data) {
    return (static_cast<Run*>(data)->*F)(u);
  }

  void RunStage(size_t index) {
    const StageSpec& stage = spec_.algorithm.stages[index];
    const unsigned n = static_cast<unsigned>(space_.size());
    const auto algorithm = static_cast<nlopt_algorithm>(AlgorithmFromName(stage.algorithm));
    NloptHandle opt(nlopt_create(algorithm, n), nlopt_destroy);
    if (!opt) throw ConfigError(stage.where, "algorithm", "NLopt cannot create " + stage.algorithm);
    result_.stages.push_back({});
    StageSummary& summary = result_.stages.back();
    summary.algorithm = nlopt_algorithm_to_string(algorithm);
    current_stage_ = summary.algorithm;
    current_summary_ = &summary;
    opt_ = opt.get();
    auto check = [&](nlopt_result r, const std::string& what) {
      if (r < 0) {
        throw ConfigError(stage.where, "algorithm.stages",
                          "NLopt rejected " + what + " for " + summary.algorithm +
                              (nlopt_get_errmsg(opt.get()) ? std::string(": ") + nlopt_get_errmsg(opt.get()) : ""));
      }
    };
    check(nlopt_set_lower_bounds1(opt.get(), 0.0), "the bounds");
    check(nlopt_set_upper_bounds1(opt.get(), 1.0), "the bounds");
    check(nlopt_set_min_objective(opt.get(), &Run::Thunk<&Run::Objective>, this), "the objective");
    check(nlopt_set_maxeval(opt.get(), stage.max_evaluations), "max_evaluations");
    if (stage.max_time_s > 0) check(nlopt_set_maxtime(opt.get(), stage.max_time_s), "max_time_s");
    if (stage.ftol_rel > 0) check(nlopt_set_ftol_rel(opt.get(), stage.ftol_rel), "ftol_rel");
    if (stage.ftol_abs > 0) check(nlopt_set_ftol_abs(opt.get(), stage.ftol_abs), "ftol_abs");
    if (stage.xtol_rel > 0) check(nlopt_set_xtol_rel(opt.get(), stage.xtol_rel), "xtol_rel");
    if (stage.initial_step > 0) check(nlopt_set_initial_step1(opt.get(), stage.initial_step), "initial_step");
    if (stage.population > 0) {
      check(nlopt_set_population(opt.get(), static_cast<unsigned>(stage.population)), "population");
    }
    if (!stage.local_algorithm.empty()) {
      const auto local_alg = static_cast<nlopt_algorithm>(AlgorithmFromName(stage.local_algorithm));
      NloptHandle local(nlopt_create(local_alg, n), nlopt_destroy);
      nlopt_set_lower_bounds1(local.get(), 0.0);
      nlopt_set_upper_bounds1(local.get(), 1.0);
      if (stage.local_max_evaluations > 0) {
        nlopt_set_maxeval(local.get(), stage.local_max_evaluations);
      } else {
        nlopt_set_xtol_rel(local.get(), kDefaultLocalXtolRel);
      }
      check(nlopt_set_local_optimizer(opt.get(), local.get()), "local_algorithm");
    }
    if (spec_.constraint.nlopt()) {
      check(nlopt_add_inequality_constraint(opt.get(), &Run::Thunk<&Run::Constraint>, this, 0.0),
            "the T_max constraint");
    }
    // Deterministic: the same seed per stage, so a resumed run retraces the same points.
    nlopt_srand(static_cast<unsigned long>(spec_.algorithm.seed + index));
    std::vector<double> x = best_u_.empty() ? space_.initial_unit() : best_u_;
    double f = 0;
    const nlopt_result r = Speculates(stage.algorithm) && options_.speculative_batch > 1
                               ? RunSpeculativeStage(stage, index, x)
                               : nlopt_optimize(opt.get(), x.data(), &f);
    current_summary_ = nullptr;
    if (fatal_) std::rethrow_exception(fatal_);
    if (r == NLOPT_INVALID_ARGS && summary.objective_calls == 0) {
      check(r, "the stage settings (dimension " + std::to_string(n) + ")");
    }
    summary.result = nlopt_result_to_string(r);
    summary.best_cost = best_.result.cost;
  }

  // ---- DIRECT stages: NLopt's path replayed, the unknown points ahead of it simulated together ----
  //
  // NLopt asks for one point at a time. A pass runs the whole stage afresh (same seed, same start):
  // points already known are answered exactly; at the first unknown point the pass goes on with a
  // placeholder value and collects up to TuneOptions::speculative_batch unknown points, which are then simulated
  // in one SimulateBatch call; the next pass starts over. The pass that meets no unknown point is
  // NLopt's path with true values only, the same as sequential calls: same points, same order, same
  // result. Only points on that path are journaled (when a pass reaches them with every earlier
  // value known), so history.csv, resume and the best point are what sequential evaluation gives;
  // points simulated ahead that the path never reaches are dropped (TuneResult::speculative_unused).
  // NLopt's own work per pass is microseconds per point.

  double SpeculativeObjective(const double* u) noexcept {
    try {
      const long long call = pass_calls_++;
      Point p = At(u);
      const std::string key = Journal::Key(p.values);
      const JournalEntry* hit = journal_.Find(key);
      if (call < path_done_) return hit->result.cost;  // on the path, handled by an earlier pass
      if (on_path_) {
        const JournalEntry* entry = hit;
        if (hit != nullptr) {
          ++result_.journal_hits;
        } else if (auto it = ahead_.find(key); it != ahead_.end()) {
          entry = &AppendToJournal(p.values, std::move(it->second));
          ahead_.erase(it);
        }
        if (entry != nullptr) {
          ++path_done_;
          ++result_.objective_calls;
          ++current_summary_->objective_calls;
          Consider(*entry, p.u);
          Progress(entry->result.cost);  // once per point of the path, as sequential calls report
          return entry->result.cost;
        }
        on_path_ = false;  // the first unknown point: the values from here on are placeholders
        if (!speculate_) {
          nlopt_force_stop(opt_);  // stopping: the path ends where sequential evaluation would
          return last_cost_;
        }
      } else {
        if (hit != nullptr) return hit->result.cost;
        if (auto it = ahead_.find(key); it != ahead_.end()) return it->second.cost;
      }
      // equal values <=> equal keys (RoundTrip is exact)
      const auto same = [&](const Point& q) { return q.values == p.values; };
      if (std::none_of(pending_.begin(), pending_.end(), same)) pending_.push_back(std::move(p));
      if (static_cast<int>(pending_.size()) >= options_.speculative_batch) nlopt_force_stop(opt_);
    } catch (...) {
      Fail();
    }
    return last_cost_;  // placeholder: the last true value on the path
  }

  nlopt_result RunSpeculativeStage(const StageSpec& stage, size_t index, const std::vector<double>& start) {
    nlopt_set_min_objective(opt_, &Run::Thunk<&Run::SpeculativeObjective>, this);
    nlopt_set_maxtime(opt_, 0.0);  // a pass is short; the stage's time budget is kept below
    const auto stage_start = Clock::now();
    bool timed_out = false;
    path_done_ = 0;
    ahead_.clear();
    speculate_ = true;
    for (;;) {
      pass_calls_ = 0;
      on_path_ = true;
      pending_.clear();
      last_cost_ = best_.result.cost;
      std::vector<double> x = start;
      double f = 0;
      nlopt_srand(static_cast<unsigned long>(spec_.algorithm.seed + index));
      const nlopt_result r = nlopt_optimize(opt_, x.data(), &f);
      if (fatal_) return NLOPT_FORCED_STOP;
      if (!speculate_ || pending_.empty()) {
        result_.speculative_unused += static_cast<long long>(ahead_.size());
        ahead_.clear();
        // a pass with true values only is NLopt's own run; a stopping pass ended at an unknown point
        if (on_path_) return r;
        return timed_out ? NLOPT_MAXTIME_REACHED : NLOPT_FORCED_STOP;
      }
      timed_out = stage.max_time_s > 0 &&
                  std::chrono::duration<double>(Clock::now() - stage_start).count() >= stage.max_time_s;
      if (ShouldStop() || timed_out) {
        speculate_ = false;  // one more pass journals what is known and stops at the first unknown
        continue;
      }
      std::vector<CandidateGains> gains;
      for (const Point& q : pending_) gains.push_back(space_.ToGains(q.values));
      std::vector<CandidateResult> scored = evaluator_.Evaluate(gains, nullptr);
      for (size_t i = 0; i < pending_.size(); ++i) {
        ahead_.emplace(Journal::Key(pending_[i].values), std::move(scored[i]));
      }
    }
  }

  void RunRefine() {
    current_stage_ = "refine";
    result_.refine_cost_before = best_.result.cost;
    const int m = evaluator_.ResidualCount(spec_.refine);
    RefineOracle oracle = [this](const std::vector<std::vector<double>>& us) {
      std::vector<Point> points;
      for (const auto& u : us) points.push_back(At(u.data()));
      std::vector<std::vector<double>> residuals;
      const std::vector<JournalEntry> entries = EvaluatePoints(points, &residuals);
      result_.objective_calls += static_cast<long long>(us.size());
      Progress(entries.empty() ? best_.result.cost : entries.back().result.cost);
      std::vector<RefinePoint> out;
      for (size_t i = 0; i < us.size(); ++i) {
        out.push_back({entries[i].result.feasible(), std::move(residuals[i])});
      }
      return out;
    };
    result_.refine = Refine(oracle, best_u_, m, spec_.refine, options_.interrupt);
    if (options_.interrupt != nullptr && options_.interrupt->load()) Interrupted();
    result_.refine_cost_after = EvaluatePoints({At(result_.refine.u.data())}, nullptr).front().result.cost;
  }

  const TuningSpec& spec_;
  TuneOptions options_;
  ParameterSpace space_;
  CandidateEvaluator evaluator_;
  Journal journal_;
  Clock::time_point start_;
  TuneResult result_;
  long long budget_ = 0;

  JournalEntry best_;  ///< evaluation 0 until the first point is considered
  std::vector<double> best_u_;

  std::string current_stage_;
  StageSummary* current_summary_ = nullptr;
  nlopt_opt opt_ = nullptr;  ///< the running stage's optimiser
  double last_cost_ = 0;
  // speculative DIRECT stages (RunSpeculativeStage)
  long long pass_calls_ = 0;  ///< objective calls of the current pass
  long long path_done_ = 0;   ///< calls of NLopt's path already answered with true values
  bool on_path_ = true;       ///< no placeholder value returned yet in this pass
  bool speculate_ = true;     ///< false: the pass stops at the first unknown point
  std::vector<Point> pending_;  ///< unknown points of this pass, to simulate together
  std::unordered_map<std::string, CandidateResult> ahead_;  ///< simulated, not yet on the path
  bool stop_ = false;
  std::exception_ptr fatal_;
};

}  // namespace

void CheckTuningAgainstScenario(const Scenario& base, const TuningSpec& spec) {
  // The refinement's sampling must fit the scenario's step; say so before anything runs.
  if (!spec.refine.enabled) return;
  SimOptions sim = base.simulation;
  sim.record_interval = spec.refine.sample_interval_s;
  try {
    sim.Validate("simulation");
  } catch (const FieldError&) {
    FailAcross(spec, "refine.sample_interval_s", spec.refine.sample_interval_s,
               "sample_interval_s is a whole multiple of the scenario's simulation.dt = " +
                   RoundTrip(base.simulation.dt) + " and at most its duration");
  }
}

TuneResult Tune(const Scenario& base, const TuningSpec& spec, const TuneOptions& options) {
  Run run(base, spec, options);
  return run.Execute();
}

}  // namespace ftq::tuning
