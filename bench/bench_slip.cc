// bench_slip — cost of one slip analysis (twistfit::analysis::SlipAnalysis) per test, in-process.
// Synthetic ramps from the exact model (tests/analysis/synthetic.h: seed Fig. 3 truth, mu 0.27,
// G 3.42 MPa, eta 6658 Pa s, a 5 mm, P 20.05 N), omega 0.05 rad/s to 0.3 rad (4.8 twist scales,
// deep into slip), i.i.d. noise of 2 % of the plateau (fixed seed); a given (`--a 5mm`).
// Issue 10's budget: <= 1 ms per 1000-point test. The counter `per_1000_points` (seconds) divides
// the time by the points / 1000 so that it can be read under load and across sizes.
//
//   slip/points/N        one test of N points (N = 300, 1000, 3000, 10000)
//   slip/stick_slip      1000 points with a 15 % static peak before the plateau
//   slip/no_full_slip    1000 points ending at 0.3 twist scales: the labelled extrapolation
//                        (a FitTorsion of the loading curve with the exact evaluator) included
//
//   bench_slip --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "synthetic.h"  // tests/analysis
#include "twistfit/analysis/slip.h"
#include "twistfit/model/torsion.h"

namespace {

namespace analysis = twistfit::analysis;
namespace model = twistfit::model;
using twistfit::testing::kP;
using twistfit::testing::kTruth;

analysis::TorsionTest MakeTest(int points, double beta_max, double static_excess = 0) {
  const double sigma = 0.02 * model::FullSlipTorque(kTruth.mu, kP, kTruth.a);
  analysis::TorsionTest t = twistfit::testing::Ramp(kTruth, 0.05, beta_max, points, sigma, 20261215);
  if (static_excess > 0) {  // a peak of `static_excess` at x = 1 decaying over 0.02 rad
    const double scale = kTruth.mu * kP / (kTruth.G * kTruth.a * kTruth.a), b0 = scale;
    for (std::size_t i = 0; i < t.beta_rad.size(); ++i) {
      const double b = t.beta_rad[i];
      const double bump = b < b0 ? b / b0 : std::exp(-(b - b0) / 0.02);
      t.torque_Nm[i] += static_excess * model::FullSlipTorque(kTruth.mu, kP, kTruth.a) * bump;
    }
  }
  return t;
}

void Run(benchmark::State& state, const analysis::TorsionTest& test, const char* expected) {
  analysis::SlipOptions o;
  o.a = kTruth.a;
  const std::vector<analysis::TorsionTest> tests{test};
  analysis::SlipResult r = analysis::SlipAnalysis(tests, o);  // warm-up (master-curve tables)
  if (r.status != expected) state.SkipWithError(("status " + r.status).c_str());
  for (auto _ : state) {
    r = analysis::SlipAnalysis(tests, o);
    benchmark::DoNotOptimize(r);
  }
  const double n = static_cast<double>(test.beta_rad.size());
  // seconds per 1000 points: (time / iterations) / (n / 1000), printed with its SI prefix
  state.counters["per_1000_points"] = benchmark::Counter(static_cast<double>(state.iterations()) * n / 1000,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["points"] = n;
}

void BM_Points(benchmark::State& state) {
  Run(state, MakeTest(static_cast<int>(state.range(0)), 0.3), "ok");
}
BENCHMARK(BM_Points)->Name("slip/points")->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_StickSlip(benchmark::State& state) { Run(state, MakeTest(1000, 0.3, 0.15), "ok"); }
BENCHMARK(BM_StickSlip)->Name("slip/stick_slip")->Unit(benchmark::kMicrosecond);

void BM_NoFullSlip(benchmark::State& state) {
  const double scale = kTruth.mu * kP / (kTruth.G * kTruth.a * kTruth.a);
  Run(state, MakeTest(1000, 0.3 * scale), "no_full_slip");
}
BENCHMARK(BM_NoFullSlip)->Name("slip/no_full_slip")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
