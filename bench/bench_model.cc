// bench_model — cost of one evaluation of the master curve (f, f', f'', kp) per evaluator, and of
// the full twisting moment (M_e, S_e, c and the gradient) for the fitting evaluators.
//
// Inputs: 1000 points on [0, 4] (the body of the curve, where fits spend their time), once
// sorted (as a fit sees them: x = G a^2 beta/(mu P) shares one scale factor per test, so sorting
// by beta once keeps x sorted) and once shuffled with a fixed seed (worst case for piecewise
// tables). Scalar = one EvaluateMaster(e, x) call per point; batch = the span overload.
// items_per_second counts points; time_per_eval (s) is its inverse. Issue 2's budgets: fast <= 15 ns,
// exact <= 1 us per evaluation in a portable build (not asserted here: this is a benchmark).
//
//   bench_model --benchmark_format=json > bench.json     (scripts/speed_accuracy_chart.sh)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "twistfit/model/master_curve.h"
#include "twistfit/model/torsion.h"

namespace {

using twistfit::model::EvaluateMaster;
using twistfit::model::Evaluator;
using twistfit::model::EvaluatorName;
using twistfit::model::MasterPoint;

constexpr int kPoints = 1000;
constexpr double kMaxX = 4.0;

std::vector<double> Inputs(bool sorted) {
  std::vector<double> x(kPoints);
  // Evenly spaced with a deterministic jitter, so no point sits exactly on a piece boundary.
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  for (int i = 0; i < kPoints; ++i) x[i] = kMaxX * (i + jitter(rng)) / kPoints;
  std::sort(x.begin(), x.end());
  if (!sorted) std::shuffle(x.begin(), x.end(), rng);
  return x;
}

void SetCounters(benchmark::State& state, size_t n) {
  const auto items = static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n);
  state.SetItemsProcessed(items);
  // Seconds per point (the console shows it with an SI prefix: "12.5n" = 12.5 ns).
  state.counters["time_per_eval"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                  benchmark::Counter::kInvert);
}

void MasterScalar(benchmark::State& state, Evaluator e, bool sorted) {
  const std::vector<double> x = Inputs(sorted);
  benchmark::DoNotOptimize(EvaluateMaster(e, 0.5));  // builds `fast` tables outside the timing
  for (auto _ : state) {
    for (double xi : x) {
      MasterPoint p = EvaluateMaster(e, xi);
      benchmark::DoNotOptimize(p);
    }
    benchmark::ClobberMemory();
  }
  SetCounters(state, x.size());
}

void MasterBatch(benchmark::State& state, Evaluator e, bool sorted) {
  const std::vector<double> x = Inputs(sorted);
  std::vector<MasterPoint> out(x.size());
  benchmark::DoNotOptimize(EvaluateMaster(e, 0.5));
  for (auto _ : state) {
    EvaluateMaster(e, x, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, x.size());
}

// The moment as a fit evaluates it: M_e, S_e, c, M_v and the analytic gradient, in SI units
// (seed figure 3 parameters; beta spans x in [0, 4]).
void Moment(benchmark::State& state, Evaluator e, bool sorted, bool gradient) {
  const twistfit::model::Params p{0.27, 3.42e6, 6658, 5.0e-3};
  const double P = 20.05, omega = 0.1;
  const double beta0 = p.mu * P / (p.G * p.a * p.a);
  std::vector<double> beta = Inputs(sorted);
  for (double& b : beta) b *= beta0;
  twistfit::model::MomentGradient g;
  benchmark::DoNotOptimize(EvaluateMaster(e, 0.5));
  for (auto _ : state) {
    for (double b : beta) {
      auto m = twistfit::model::TwistMoment(p, P, b, omega, e, gradient ? &g : nullptr);
      benchmark::DoNotOptimize(m);
      benchmark::DoNotOptimize(g);
    }
    benchmark::ClobberMemory();
  }
  SetCounters(state, beta.size());
}

}  // namespace

int main(int argc, char** argv) {
  const Evaluator all[] = {Evaluator::kFast, Evaluator::kExact, Evaluator::kSeries,
                           Evaluator::kLubkin};
  for (Evaluator e : all) {
    const std::string name(EvaluatorName(e));
    for (bool sorted : {true, false}) {
      const std::string order = sorted ? "sorted" : "unsorted";
      auto* s = benchmark::RegisterBenchmark(("master/" + name + "/scalar/" + order).c_str(),
                                             MasterScalar, e, sorted);
      auto* b = benchmark::RegisterBenchmark(("master/" + name + "/batch/" + order).c_str(),
                                             MasterBatch, e, sorted);
      if (e == Evaluator::kLubkin) {  // ~ms per sweep: a few iterations are plenty
        s->Iterations(3);
        b->Iterations(3);
      }
    }
  }
  for (Evaluator e : {Evaluator::kFast, Evaluator::kExact}) {
    const std::string name(EvaluatorName(e));
    for (bool sorted : {true, false}) {
      const std::string order = sorted ? "sorted" : "unsorted";
      benchmark::RegisterBenchmark(("moment/" + name + "/value/" + order).c_str(), Moment, e,
                                   sorted, false);
      benchmark::RegisterBenchmark(("moment/" + name + "/gradient/" + order).c_str(), Moment, e,
                                   sorted, true);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
