// tests/model/reference_table.h — the committed high-precision tables of the master curve and
// the error measure used by the accuracy tests (Boost.Math style: errors in units of the
// double epsilon against the unrounded reference).
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>
#include <charconv>
#include <vector>

namespace twistfit::model::testing {

// One row of data/reference/master_curve_mp.csv (scripts/gen_master_reference.py, 30 digits).
// x is an exact double (written as its shortest repr); the other columns are kept both
// rounded to double and, for the error, as long double (64-bit significand on x86-64), so that
// a correctly rounded result scores <= 0.5 eps instead of up to 1.
struct RefRow {
  double x = 0;
  long double f = 0, dfdx = 0, d2fdx2 = 0, kp = 0, cond = 0;
  int line = 0;
};

inline std::string ReferencePath() {
  return std::string(TWISTFIT_SOURCE_DIR) + "/data/reference/master_curve_mp.csv";
}

inline bool ParseDouble(const std::string& s, double* out) {
  const char* b = s.data();
  const char* e = b + s.size();
  auto r = std::from_chars(b, e, *out);
  return r.ec == std::errc() && r.ptr == e;
}

// strtold in the "C" locale (the test never changes the locale); from_chars for long double is
// not in every libstdc++ the project builds with.
inline bool ParseLongDouble(const std::string& s, long double* out) {
  char* end = nullptr;
  *out = std::strtold(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// Reads the table; on failure returns an empty vector and sets *error to "path:line: why".
inline std::vector<RefRow> LoadReference(const std::string& path, std::string* error) {
  std::vector<RefRow> rows;
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open (run scripts/gen_master_reference.py)";
    return {};
  }
  std::string line;
  int n = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "x,f,dfdx,d2fdx2,kp,cond_stiffness") {
        *error = path + ":" + std::to_string(n) + ": unexpected header '" + line + "'";
        return {};
      }
      header = true;
      continue;
    }
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    RefRow r;
    r.line = n;
    if (c.size() != 6 || !ParseDouble(c[0], &r.x) || !ParseLongDouble(c[1], &r.f) ||
        !ParseLongDouble(c[2], &r.dfdx) || !ParseLongDouble(c[3], &r.d2fdx2) ||
        !ParseLongDouble(c[4], &r.kp) || !ParseLongDouble(c[5], &r.cond)) {
      *error = path + ":" + std::to_string(n) + ": malformed row '" + line + "'";
      return {};
    }
    rows.push_back(r);
  }
  if (rows.empty()) *error = path + ": no rows";
  return rows;
}

inline constexpr long double kEps = DBL_EPSILON;  // 2^-52

// |computed - ref| / max(|ref|, DBL_MIN) / eps. Below DBL_MIN the unit becomes the subnormal
// spacing 2^-1074 (= DBL_MIN eps), so a result correctly rounded to a subnormal scores <= 0.5.
// NaN, or an infinity where the reference is finite, scores +inf.
inline long double ErrorEps(double computed, long double ref) {
  if (std::isnan(computed)) return std::numeric_limits<long double>::infinity();
  if (static_cast<long double>(computed) == ref) return 0;
  if (std::isinf(computed)) return std::numeric_limits<long double>::infinity();
  const long double den = std::max(std::fabs(ref), static_cast<long double>(DBL_MIN));
  return std::fabs(static_cast<long double>(computed) - ref) / den / kEps;
}

// Running statistics of an error: max with its location, RMS.
struct ErrorStats {
  long double max = 0;
  double where = std::numeric_limits<double>::quiet_NaN();
  int where_line = 0;
  long double sum_sq = 0;
  long n = 0;
  long n_inf = 0;  // NaN or infinite results (excluded from the RMS)

  void Add(long double e, double x, int line) {
    ++n;
    if (std::isinf(e)) {
      ++n_inf;
    } else {
      sum_sq += e * e;
    }
    if (n == 1 || e > max) {
      max = e;
      where = x;
      where_line = line;
    }
  }
  long double Rms() const { return n > n_inf ? std::sqrt(sum_sq / (n - n_inf)) : 0; }
};

}  // namespace twistfit::model::testing
