// study_pool.h — what the study apps (coverage_study, stability_map, fit_methods) share: a thread
// pool over N independent work items with progress on stderr, the median of the finite values;
// and QuietSolverLog (fit/solver_log.h) for their main.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>

#include "twistfit/fit/solver_log.h"  // QuietSolverLog, for the apps' main (the stability map printed ~900 Ceres lines)

namespace twistfit::studies {


// Runs work(0..N-1) on `threads` threads (0: all cores); item i's result must depend on i only
// (then the report does not depend on the thread count). Progress on stderr when `progress`: a
// rewritten line on a terminal, a line per 10 % otherwise (logs), "WHAT: d/N UNIT ...".
// Returns the wall time [s]; *threads_used is set to the threads run.
inline double RunPool(int N, int threads, bool progress, const char* what, const char* unit,
                      const std::function<void(int)>& work, int* threads_used = nullptr) {
  threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, N));
  if (threads_used) *threads_used = threads;
  std::atomic<int> next{0}, done{0};
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k)
    pool.emplace_back([&] {
      for (int i; (i = next.fetch_add(1)) < N;) {
        work(i);
        done.fetch_add(1);
      }
    });
  const bool tty = isatty(STDERR_FILENO) != 0;
  int last_decile = 0;
  while (done.load() < N) {
    std::this_thread::sleep_for(std::chrono::milliseconds(tty ? 250 : 1000));
    if (!progress) continue;
    const int d = done.load();
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double left = d > 0 ? el * (N - d) / d : 0;
    if (tty) {
      std::fprintf(stderr, "\r%s: %d/%d %s (%.0f %%), %.0f s elapsed, ~%.0f s left   ", what, d, N, unit, 100.0 * d / N, el, left);
    } else if (10 * d / N > last_decile) {
      last_decile = 10 * d / N;
      std::fprintf(stderr, "%s: %d/%d %s, %.0f s elapsed, ~%.0f s left\n", what, d, N, unit, el, left);
    }
  }
  for (auto& th : pool) th.join();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) std::fprintf(stderr, "%s%s: %d %s in %.1f s on %d threads\n", tty ? "\n" : "", what, N, unit, elapsed, threads);
  return elapsed;
}

// Median of the finite values (NaN when there are none).
inline double Median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace twistfit::studies
