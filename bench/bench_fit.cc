// Benchmarks of the fit engine (twistfit::fit) on a synthetic 1000-point viscoelastic-like
// torque curve with 4 parameters: M(beta, omega) = m g(k beta / m) + c omega + d, i.e. an
// elastic part saturating at the slip torque m with initial stiffness k, a viscous part c omega
// and an offset d; g(z) = z / sqrt(1 + z^2) (~2 ns/point, close to the vectorised master curve
// of ../shared/docs/performance.md) or tanh (~14 ns/point, libm; the scalar end). Analytic Jacobian, one
// cost function for all residuals (the fit layer's contract). Budgets (issue 4, portable
// build): Wald <= 300 us median, profile <= 5 ms. BM_ModelEval gives the model's own cost per
// evaluation; a fit makes ~8 of them (the start, SolverReport::residual_evaluations, the polish).
// Run: bench_fit --benchmark_repetitions=15 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "twistfit/fit/least_squares.h"

namespace {

using twistfit::fit::Fit;
using twistfit::fit::FitOptions;
using twistfit::fit::FitResult;
using twistfit::fit::IntervalMethod;
using twistfit::fit::Problem;

struct Curve {
  std::vector<double> beta, omega, torque;
};

enum class Shape { kAlgebraic, kTanh };

Curve MakeCurve(int n, Shape shape = Shape::kAlgebraic) {
  std::mt19937_64 g(42);
  std::normal_distribution<double> noise(0, 2e-5);
  Curve c;
  const double m = 4e-3, k = 2e-2, visc = 1e-3, d = 1e-5;
  for (int i = 0; i < n; ++i) {
    const double t = i / (n - 1.0);
    c.beta.push_back(1.0 * t);
    c.omega.push_back(0.1 + 0.05 * std::sin(12 * t));
    const double z = k * c.beta.back() / m;
    const double e = shape == Shape::kTanh ? std::tanh(z) : z / std::sqrt(1 + z * z);
    c.torque.push_back(m * e + visc * c.omega.back() + d + noise(g));
  }
  return c;
}


// g(z) and g'(z).
inline void G(Shape s, double z, double* g, double* dg) {
  if (s == Shape::kTanh) {
    const double t = std::tanh(z);
    *g = t;
    *dg = 1 - t * t;
  } else {
    const double q = 1 / std::sqrt(1 + z * z);
    *g = z * q;
    *dg = q * q * q;
  }
}

Problem MakeProblem(const Curve& c, Shape shape = Shape::kAlgebraic) {
  Problem pb;
  const int n = static_cast<int>(c.beta.size());
  pb.model.num_params = 4;
  pb.model.num_residuals = n;
  pb.model.eval = [&c, n, shape](const double* p, double* r, double* J) {
    const double m = p[0], k = p[1], visc = p[2], d = p[3];
    for (int i = 0; i < n; ++i) {
      const double z = k * c.beta[i] / m;
      double g, dg;
      G(shape, z, &g, &dg);
      r[i] = c.torque[i] - (m * g + visc * c.omega[i] + d);
      if (J != nullptr) {
        J[i] = -(g - z * dg);  // d/dm [m g(k b / m)]; column-major
        J[n + i] = -(c.beta[i] * dg);
        J[2 * n + i] = -c.omega[i];
        J[3 * n + i] = -1;
      }
    }
    return true;
  };
  const char* names[] = {"m", "k", "c", "d"};
  const double starts[] = {3e-3, 1e-2, 5e-4, 0};
  for (int j = 0; j < 4; ++j) {
    twistfit::fit::ParameterSpec ps;
    ps.name = names[j];
    ps.start = starts[j];
    // Positive parameters on a log scale: the bound at 0 is then implicit and costs nothing
    // (a Ceres bound makes LM run a projected line search with a Jacobian per step).
    if (j < 2) {
      ps.lower = 0;
      ps.transform = twistfit::fit::Transform::kLog;
    }
    ps.scale = j == 3 ? 1e-5 : 0;
    pb.parameters.push_back(ps);
  }
  pb.observations = c.torque;
  return pb;
}

void Run(benchmark::State& state, IntervalMethod method, int bootstrap_samples = 400,
         Shape shape = Shape::kAlgebraic) {
  const Curve c = MakeCurve(static_cast<int>(state.range(0)), shape);
  const Problem pb = MakeProblem(c, shape);
  FitOptions opt;
  opt.interval_method = method;
  opt.bootstrap_samples = bootstrap_samples;
  FitResult last;
  for (auto _ : state) {
    FitResult r = Fit(pb, opt);
    if (!r.usable()) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r);
    last = std::move(r);
  }
  state.counters["iterations"] = last.solver.iterations;
  state.counters["ceres_evals"] =
      last.solver.residual_evaluations + last.solver.jacobian_evaluations;
}

void BM_FitWald(benchmark::State& s) { Run(s, IntervalMethod::kWald); }
void BM_FitProfile(benchmark::State& s) { Run(s, IntervalMethod::kProfile); }
void BM_FitBootstrap200(benchmark::State& s) { Run(s, IntervalMethod::kBootstrap, 200); }
void BM_FitWaldTanh(benchmark::State& s) { Run(s, IntervalMethod::kWald, 400, Shape::kTanh); }
void BM_FitProfileTanh(benchmark::State& s) { Run(s, IntervalMethod::kProfile, 400, Shape::kTanh); }

// The model evaluation alone (residuals + Jacobian), for reference.
void BM_ModelEval(benchmark::State& state) {
  const Curve c = MakeCurve(static_cast<int>(state.range(0)));
  const Problem pb = MakeProblem(c, state.range(1) ? Shape::kTanh : Shape::kAlgebraic);
  std::vector<double> r(c.beta.size()), J(4 * c.beta.size());
  const double p[] = {4e-3, 2e-2, 1e-3, 1e-5};
  for (auto _ : state) {
    pb.model.eval(p, r.data(), J.data());
    benchmark::DoNotOptimize(r.data());
    benchmark::DoNotOptimize(J.data());
  }
}

// Medians are the budget's measure; the minimum is added because the shared 2-core build machine
// is often loaded several times over, which inflates every other statistic.
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

BENCHMARK(BM_ModelEval)->Args({1000, 0})->Args({1000, 1})->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);
BENCHMARK(BM_FitWald)->Arg(1000)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);
BENCHMARK(BM_FitProfile)->Arg(1000)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);
BENCHMARK(BM_FitWaldTanh)->Arg(1000)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);
BENCHMARK(BM_FitProfileTanh)->Arg(1000)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);
BENCHMARK(BM_FitBootstrap200)->Arg(1000)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", Min);

}  // namespace

BENCHMARK_MAIN();
