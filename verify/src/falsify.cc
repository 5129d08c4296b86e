#include "ftq/verify/falsify.h"

#include <nlopt.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ftq::verify {
namespace {

struct SearchState {
  const BoxObjective* objective;
  BoxSearchRun* run;
};

double NloptObjective(unsigned n, const double* x, double* grad, void* data) {
  auto* s = static_cast<SearchState*>(data);
  (void)grad;  // derivative-free algorithms only (checked by FalsificationOptions validation)
  std::vector<double> point(x, x + n);
  double value = kFailedValue;
  try {
    value = (*s->objective)(point);
    if (!std::isfinite(value)) {
      value = kFailedValue;
      ++s->run->failed;
    }
  } catch (...) {
    ++s->run->failed;
  }
  ++s->run->evaluations;
  if (s->run->evaluations == 1 || value > s->run->best_value) {
    s->run->best_value = value;
    s->run->best = point;
  }
  return value;
}

BoxSearchRun SearchOne(const BoxObjective& objective, const std::vector<double>& start,
                       const FalsificationOptions& o) {
  BoxSearchRun run;
  const unsigned d = static_cast<unsigned>(start.size());
  run.start.resize(d);
  for (unsigned i = 0; i < d; ++i) run.start[i] = std::clamp(start[i], -1.0, 1.0);
  SearchState state{&objective, &run};
  // The start is evaluated once on its own so that start_value is exact whatever NLopt does first.
  run.start_value = NloptObjective(d, run.start.data(), nullptr, &state);
  if (d == 0 || o.evaluations <= 1) {
    run.stop = "MAXEVAL_REACHED";
    return run;
  }
  nlopt::opt opt(o.algorithm.c_str(), d);
  opt.set_lower_bounds(std::vector<double>(d, -1.0));
  opt.set_upper_bounds(std::vector<double>(d, 1.0));
  opt.set_max_objective(NloptObjective, &state);
  opt.set_maxeval(o.evaluations - 1);
  opt.set_xtol_abs(o.xtol);
  opt.set_initial_step(o.initial_step);
  std::vector<double> x = run.start;
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, f);
    run.stop = nlopt_result_to_string(static_cast<nlopt_result>(r));
  } catch (const nlopt::roundoff_limited&) {
    run.stop = "ROUNDOFF_LIMITED";
  } catch (const std::exception& e) {
    run.stop = std::string("FAILURE: ") + e.what();
  }
  return run;
}

}  // namespace

std::vector<BoxSearchRun> MaximizeFromStarts(const std::vector<BoxObjective>& objectives,
                                             const std::vector<std::vector<double>>& starts,
                                             const FalsificationOptions& options, int threads) {
  if (objectives.size() != starts.size()) {
    throw std::invalid_argument("MaximizeFromStarts: one objective per start");
  }
  std::vector<BoxSearchRun> runs(starts.size());
  const int n = static_cast<int>(starts.size());
  tbb::task_arena arena(threads > 0 ? threads : tbb::this_task_arena::max_concurrency());
  arena.execute([&] {
    tbb::parallel_for(0, n, [&](int i) { runs[i] = SearchOne(objectives[i], starts[i], options); });
  });
  return runs;
}

std::vector<BoxSearchRun> MaximizeFromStarts(const BoxObjective& objective,
                                             const std::vector<std::vector<double>>& starts,
                                             const FalsificationOptions& options, int threads) {
  return MaximizeFromStarts(std::vector<BoxObjective>(starts.size(), objective), starts, options, threads);
}

FalsificationResult FalsifySettling(const VerifyProblem& p, const OutcomeStore& mc) {
  FalsificationResult result;
  const FalsificationOptions& fo = p.options.falsification;
  if (fo.starts == 0 || mc.size() == 0) return result;
  const OffsetVector h = p.options.sampling.HalfWidths();
  for (int i = 0; i < kOffsetDims; ++i) {
    if (h[i] > 0.0) result.dims.push_back(i);
  }
  // The worst samples: largest score first, ties by index (a deterministic order); one (score,
  // index) pair per sample is held, and the starts' outcomes alone are read back.
  std::vector<std::pair<double, long long>> ranked;
  mc.ForEach([&](long long i, const SampleOutcome& o) { ranked.emplace_back(o.score, i); });
  const size_t count = std::min(ranked.size(), static_cast<size_t>(fo.starts));
  const auto worse = [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  };
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(count), ranked.end(), worse);
  std::vector<SampleOutcome> worst;
  for (size_t k = 0; k < count; ++k) worst.push_back(mc.At(ranked[k].second));
  ranked = {};

  auto to_offsets = [&](const std::vector<double>& u) {
    OffsetVector d{};
    for (size_t k = 0; k < result.dims.size(); ++k) d[result.dims[k]] = u[k] * h[result.dims[k]];
    return d;
  };
  // Each search keeps the disturbance stream of the sample it starts from: it varies the initial
  // condition, not the noise realisation.
  std::vector<std::vector<double>> starts;
  std::vector<std::uint64_t> streams;
  std::vector<BoxObjective> objectives;
  for (const SampleOutcome& o : worst) {
    std::vector<double> u;
    for (int dim : result.dims) u.push_back(o.offsets[dim] / h[dim]);
    starts.push_back(std::move(u));
    streams.push_back(o.stream);
    objectives.push_back([&, stream = o.stream](const std::vector<double>& x) {
      // One instance, one thread: the parallelism is across starts.
      return EvaluateOffsets(p, {to_offsets(x)}, {stream}, /*threads=*/1)[0].score;
    });
  }
  const std::vector<BoxSearchRun> runs = MaximizeFromStarts(objectives, starts, fo, p.options.threads);

  std::vector<OffsetVector> best_offsets;
  for (const BoxSearchRun& r : runs) best_offsets.push_back(to_offsets(r.best));
  const std::vector<SampleOutcome> confirmed = EvaluateOffsets(p, best_offsets, streams, p.options.threads);
  double best = -1e300;
  for (size_t i = 0; i < runs.size(); ++i) {
    FalsificationRun fr;
    fr.start_sample = worst[i].index;
    fr.search = runs[i];
    fr.best = confirmed[i];
    fr.best.index = -1;
    result.simulations += runs[i].evaluations;
    result.failed += runs[i].failed;
    if (confirmed[i].score > best) {
      best = confirmed[i].score;
      result.best_run = static_cast<int>(i);
    }
    result.runs.push_back(std::move(fr));
  }
  result.simulations += static_cast<long long>(runs.size());  // the confirmation runs
  return result;
}

}  // namespace ftq::verify
