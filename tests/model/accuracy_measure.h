// tests/model/accuracy_measure.h — the error of one master-curve evaluator over the reference
// table (data/reference/master_curve_mp.csv), overall and per region of x, shared by
// test_master_accuracy (which asserts the budgets) and accuracy_summary (which writes the
// numbers of the speed/accuracy chart; scripts/accuracy_summary.sh).
#pragma once

#include <array>
#include <cfloat>
#include <cmath>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "reference_table.h"
#include "twistfit/model/master_curve.h"

namespace twistfit::model::testing {

struct Region {
  const char* name;
  double lo, hi;  // lo <= x < hi
};
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline const Region kRegions[] = {
    {"[0, 1e-308)", 0, DBL_MIN},
    {"[1e-308, 1e-100)", DBL_MIN, 1e-100},
    {"[1e-100, 1e-20)", 1e-100, 1e-20},
    {"[1e-20, 1e-8)", 1e-20, 1e-8},
    {"[1e-8, 1e-3)", 1e-8, 1e-3},
    {"[1e-3, 0.1)", 1e-3, 0.1},
    {"[0.1, 33/128]", 0.1, std::nextafter(33.0 / 128, 1.0)},
    {"(33/128, 3/8)", std::nextafter(33.0 / 128, 1.0), 0.375},
    {"[3/8, 1)", 0.375, 1},
    {"[1, 1.5)", 1, 1.5},
    {"[1.5, 2)", 1.5, 2},
    {"[2, 3.25)", 2, 3.25},
    {"[3.25, 60)", 3.25, 60},
    {"[60, 200)", 60, 200},
    {"[200, inf)", 200, kInf},
};
inline constexpr int kNumRegions = sizeof(kRegions) / sizeof(kRegions[0]);

inline int RegionOf(double x) {
  for (int i = 0; i < kNumRegions; ++i)
    if (x >= kRegions[i].lo && x < kRegions[i].hi) return i;
  return kNumRegions - 1;
}

struct Errors {
  ErrorStats f, dfdx_raw, dfdx, kp, d2;  // dfdx, kp, d2: divided by (1 + condition number)
  ErrorStats f_valid;                     // f over the rows the evaluator flags valid
  long n_invalid = 0, n_nan = 0;
};

struct Measurement {
  Errors all;
  std::array<Errors, kNumRegions> region;
  std::vector<long double> f_err;  // per row, for pinning
};

inline Measurement Measure(Evaluator e, const std::vector<RefRow>& rows) {
  Measurement m;
  m.f_err.reserve(rows.size());
  for (const RefRow& r : rows) {
    const MasterPoint p = EvaluateMaster(e, r.x);
    const long double c = r.cond;
    const long double ef = ErrorEps(p.f, r.f);
    const long double ed = ErrorEps(p.dfdx, r.dfdx);
    const long double ek = ErrorEps(p.kp, r.kp) / (1 + c / 3);
    const long double e2 = ErrorEps(p.d2fdx2, r.d2fdx2) / (1 + c);
    m.f_err.push_back(ef);
    for (Errors* s : {&m.all, &m.region[RegionOf(r.x)]}) {
      s->f.Add(ef, r.x, r.line);
      s->dfdx_raw.Add(ed, r.x, r.line);
      s->dfdx.Add(ed / (1 + c), r.x, r.line);
      s->kp.Add(ek, r.x, r.line);
      s->d2.Add(e2, r.x, r.line);
      if (p.valid) s->f_valid.Add(ef, r.x, r.line);
      if (!p.valid) ++s->n_invalid;
      if (std::isnan(p.f) || std::isnan(p.dfdx) || std::isnan(p.kp)) ++s->n_nan;
    }
  }
  return m;
}

// Max/RMS per evaluator as JSON (f over the rows with a finite result; derivatives divided by
// their condition numbers as in test_master_accuracy.cc), in units of eps = 2^-52.
inline void WriteAccuracyJson(std::ostream& out, const std::vector<RefRow>& rows,
                              const std::vector<Evaluator>& evaluators) {
  const auto num = [](long double v) {
    if (!std::isfinite(v)) return std::string("null");
    char b[64];
    std::snprintf(b, sizeof b, "%.6Lg", v);
    return std::string(b);
  };
  out << "{\n  \"reference\": \"data/reference/master_curve_mp.csv\",\n  \"rows\": "
      << rows.size() << ",\n  \"unit\": \"eps = 2^-52, relative\",\n  \"evaluators\": [\n";
  bool first = true;
  for (Evaluator e : evaluators) {
    const Measurement m = Measure(e, rows);
    const Errors& a = m.all;
    ErrorStats finite;  // f over the rows with a finite result
    for (std::size_t i = 0; i < m.f_err.size(); ++i)
      if (!std::isinf(m.f_err[i])) finite.Add(m.f_err[i], rows[i].x, rows[i].line);
    out << (first ? "" : ",\n") << "    {\"name\": \"" << EvaluatorName(e) << "\""
        << ", \"f_max_ulp\": " << num(finite.max) << ", \"f_rms_ulp\": " << num(finite.Rms())
        << ", \"f_worst_x\": " << num(finite.where)
        << ", \"f_valid_max_ulp\": " << num(a.f_valid.max)
        << ", \"dfdx_max_ulp\": " << num(a.dfdx_raw.max)
        << ", \"dfdx_max_ulp_per_1_plus_cond\": " << num(a.dfdx.max)
        << ", \"dfdx_worst_x\": " << num(a.dfdx.where)
        << ", \"kp_max_ulp_per_1_plus_cond_3\": " << num(a.kp.max)
        << ", \"n_rows\": " << a.f.n << ", \"n_invalid\": " << a.n_invalid
        << ", \"n_nan\": " << a.n_nan << "}";
    first = false;
  }
  out << "\n  ]\n}\n";
}

}  // namespace twistfit::model::testing
