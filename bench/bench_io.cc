// Reading speed of a large TRIOS text export (../shared/docs/performance.md "Reading exports"; the issue's
// target is >= 200 MB/s). The benchmark writes its own synthetic file to /tmp once: raw-waveform
// style stress-relaxation steps with the AR-G2 column set (Torque uN.m, Displacement rad,
// Step time s, Temperature with the 32768 sentinel, Axial force N, Gap mm).
// Environment: TWISTFIT_BENCH_IO_MB (file size, default 100). BM_FormatDoubleTo / BM_FormatDecimalTo / BM_StdToChars:
// the output side, per number (items per second; their ratio survives a loaded machine);
// BM_FormatCellsTo_predict_row / BM_FormatDecimalCellsTo_convert_row: per row of predict and convert;
// BM_FormatRowBlockTo_predict: predict's rows in its blocks of 8; BM_FormatLaneDigits: the vector step.
#include <benchmark/benchmark.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "twistfit/common/format.h"
#include "twistfit/common/format_lanes.h"
#include "twistfit/io/reader.h"

namespace {

const std::string& BenchFile() {
  static const std::string path = [] {
    const char* env = std::getenv("TWISTFIT_BENCH_IO_MB");
    const double mb = env ? std::atof(env) : 100.0;
    const std::string p = "/tmp/twistfit_bench_io_" + std::to_string(static_cast<int>(mb)) + "MB.txt";
    const auto want = static_cast<std::uintmax_t>(mb * 1e6);
    if (std::filesystem::exists(p) && std::filesystem::file_size(p) >= want) return p;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    std::fputs("Filename\tbench\nInstrument name\tARG2_bench\nProcedure name\tStress relaxation\n"
               "[File Parameters]\nTrios version\t5.1.0.46403\n", f);
    std::uintmax_t written = 0;
    unsigned step = 0;
    unsigned seed = 12345;
    char line[256];
    while (written < want) {
      ++step;
      written += static_cast<std::uintmax_t>(std::fprintf(
          f, "[step]\nStress relaxation - %u\nTorque\tDisplacement\tStep time\tTemperature\tAxial force\tGap\n"
             "\xC2\xB5N.m\trad\ts\t\xC2\xB0" "C\tN\tmm\n", step));
      for (int i = 0; i < 200000 && written < want; ++i) {
        seed = seed * 1103515245u + 12345u;
        const double noise = static_cast<double>((seed >> 8) & 0xFFFF) / 65536.0 - 0.5;
        const double t = i * 5.12e-4;
        const int n = std::snprintf(line, sizeof line, "%.6g\t%.6g\t%.6g\t32768.00\t%.6g\t1.50000\n",
                                    3323.1 * (1 + 0.01 * noise) / (1 + t), 0.05 * (1 - 1 / (1 + t)) + 1e-7 * noise,
                                    t, -0.367599 + 1e-3 * noise);
        std::fwrite(line, 1, static_cast<std::size_t>(n), f);
        written += static_cast<std::uintmax_t>(n);
      }
      std::fputs("\n", f);
      ++written;
    }
    std::fclose(f);
    return p;
  }();
  return path;
}

void Run(benchmark::State& state, const twistfit::io::ReadOptions& o) {
  const std::string& path = BenchFile();
  const auto size = std::filesystem::file_size(path);
  std::size_t rows = 0;
  for (auto _ : state) {
    const auto ds = twistfit::io::ReadFile(path, o);
    rows = 0;
    for (const auto& s : ds.steps) rows += s.rows;
    benchmark::DoNotOptimize(rows);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * size));
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["file_MB"] = static_cast<double>(size) / 1e6;
}

// Every step kept in memory (convert without --step).
void BM_TriosTextAllSteps(benchmark::State& state) { Run(state, {}); }
// One step kept (convert --step 2): memory follows the step, not the file.
void BM_TriosTextOneStep(benchmark::State& state) {
  twistfit::io::ReadOptions o;
  o.step = "2";
  Run(state, o);
}
// Nothing kept (inspect).
void BM_TriosTextInspect(benchmark::State& state) {
  twistfit::io::ReadOptions o;
  o.metadata_only = true;
  Run(state, o);
}

// Output formatting per number (common/format.h): FormatDoubleTo (Dragonbox digits) and
// FormatDecimalTo (decimals of <= 15 digits by Clinger's check) against std::to_chars
// (libstdc++ 12), the same characters, on model-like doubles (17 significant
// digits, every decade from 1e-8 to 1e8) and on reader-like short decimals (file value / 1e6).
std::vector<double> FormatInputs(bool short_decimals) {
  std::vector<double> v(1 << 16);
  std::uint64_t x = 88172645463325252ull;
  for (std::size_t i = 0; i < v.size(); ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    const double u = static_cast<double>(x >> 11) * 0x1p-53;
    v[i] = short_decimals ? std::round(u * 1e6) / 1e6 * 1e-3 : u * std::pow(10.0, static_cast<double>(i % 17) - 8.0);
  }
  return v;
}
// kHow: 0 FormatDoubleTo, 1 std::to_chars, 2 FormatDecimalTo (convert's route for read values).
template <int kHow>
void BM_Format(benchmark::State& state) {
  const std::vector<double> v = FormatInputs(state.range(0) != 0);
  char buf[64];
  std::size_t bytes = 0;
  for (auto _ : state) {
    for (const double d : v) {
      char* end = kHow == 1   ? std::to_chars(buf, buf + sizeof buf, d).ptr
                  : kHow == 2 ? twistfit::FormatDecimalTo(buf, d)
                              : twistfit::FormatDoubleTo(buf, d);
      bytes += static_cast<std::size_t>(end - buf);
      benchmark::DoNotOptimize(buf);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * v.size()));
  benchmark::DoNotOptimize(bytes);
}
// Whole rows (common/format.h FormatCellsTo / FormatDecimalCellsTo), per row (items per second):
// predict's 7 cells (model-like values, omega the same in every row: copied from the row before)
// and convert's 5 (reader-like short decimals, the rate the same in every row). The argument is
// FormatCellsTo's copy (format.h FormatCopy: 0 the best the CPU has, 1 portable, 2 AVX-512 lanes,
// 3 AVX2 lanes).
template <bool kDecimal>
void BM_FormatRow(benchmark::State& state) {
  const auto copy = static_cast<twistfit::FormatCopy>(state.range(0));
  if (!twistfit::FormatCopyAvailable(copy)) return state.SkipWithError("this CPU lacks the copy");
  const std::vector<double> v = FormatInputs(kDecimal);
  constexpr std::size_t kCells = kDecimal ? 5 : 7;
  std::vector<double> rows;
  for (std::size_t i = 0; i + kCells <= v.size(); i += kCells)
    for (std::size_t k = 0; k < kCells; ++k) rows.push_back(k == (kDecimal ? 2 : 1) ? 0.2 : v[i + k]);
  const std::size_t n = rows.size() / kCells;
  char buf[8 * (twistfit::kFormatDoubleChars + 1)];
  twistfit::RowMemo memo;
  memo.copy = copy;
  std::size_t bytes = 0;
  for (auto _ : state) {
    for (std::size_t r = 0; r < n; ++r) {
      const double* row = rows.data() + r * kCells;
      char* end = kDecimal ? twistfit::FormatDecimalCellsTo(buf, row, kCells, memo, 0)
                           : twistfit::FormatCellsTo(buf, row, kCells, memo);
      bytes += static_cast<std::size_t>(end - buf);
      benchmark::DoNotOptimize(buf);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  benchmark::DoNotOptimize(bytes);
}
// The lanes' digit step alone (common/format_lanes.h LaneDigits), per call of 7 numbers (predict's
// row): what the vector part of FormatCellsTo's lanes copy costs.
void BM_FormatLaneDigits(benchmark::State& state) {
  if (!twistfit::format_lanes::LaneDigitsAvailable()) return state.SkipWithError("this CPU lacks AVX-512 F/DQ/BW/CD");
  const std::vector<double> v = FormatInputs(false);
  twistfit::format_lanes::Digits8 d;
  for (auto _ : state) {
    for (std::size_t r = 0; r + 7 <= v.size(); r += 7) {
      benchmark::DoNotOptimize(twistfit::format_lanes::LaneDigits(v.data() + r, 7, &d));
      benchmark::DoNotOptimize(d);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * (v.size() / 7)));
}
// predict's rows as predict writes them (FormatRowBlockTo, blocks of 8 rows, column-major), per row:
// the same values as BM_FormatCellsTo_predict_row; the argument is the copy, as there.
void BM_FormatRowBlockTo_predict(benchmark::State& state) {
  const auto copy = static_cast<twistfit::FormatCopy>(state.range(0));
  if (!twistfit::FormatCopyAvailable(copy)) return state.SkipWithError("this CPU lacks the copy");
  const std::vector<double> v = FormatInputs(false);
  constexpr std::size_t kCells = 7, kRows = twistfit::RowMemo::kBlockRows;
  const std::size_t blocks = v.size() / (kCells * kRows);
  std::vector<double> cells(blocks * kCells * kRows);
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t r = 0; r < kRows; ++r)
      for (std::size_t k = 0; k < kCells; ++k)
        cells[(b * kCells + k) * kRows + r] = k == 1 ? 0.2 : v[(b * kRows + r) * kCells + k];
  std::vector<char> buf(kRows * (8 * (twistfit::kFormatDoubleChars + 1) + 1));
  twistfit::RowMemo memo;
  memo.copy = copy;
  std::size_t bytes = 0;
  for (auto _ : state) {
    for (std::size_t b = 0; b < blocks; ++b) {
      char* end = twistfit::FormatRowBlockTo(buf.data(), cells.data() + b * kCells * kRows, kRows, kCells, memo);
      bytes += static_cast<std::size_t>(end - buf.data());
      benchmark::DoNotOptimize(buf.data());
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * blocks * kRows));
  benchmark::DoNotOptimize(bytes);
}
BENCHMARK(BM_FormatRowBlockTo_predict)->ArgName("copy")->Arg(0)->Arg(1)->Arg(2)->Arg(3);
BENCHMARK(BM_FormatRow<false>)->Name("BM_FormatCellsTo_predict_row")->ArgName("copy")->Arg(0)->Arg(1)->Arg(2)->Arg(3);
BENCHMARK(BM_FormatRow<true>)->Name("BM_FormatDecimalCellsTo_convert_row")->Arg(0);
BENCHMARK(BM_FormatLaneDigits);
BENCHMARK(BM_Format<0>)->Name("BM_FormatDoubleTo")->Arg(0)->Arg(1);
BENCHMARK(BM_Format<2>)->Name("BM_FormatDecimalTo")->Arg(0)->Arg(1);
BENCHMARK(BM_Format<1>)->Name("BM_StdToChars")->Arg(0)->Arg(1);

BENCHMARK(BM_TriosTextAllSteps)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_TriosTextOneStep)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_TriosTextInspect)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
