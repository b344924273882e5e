#include "nist_problems.h"

#include <ceres/jet.h>

#include <charconv>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

namespace twistfit::fit::nist {
namespace {

constexpr int kMaxParams = 9;
template <class X>
constexpr X kPi = static_cast<X>(3.141592653589793238462643383279L);
using Jet = ceres::Jet<double, kMaxParams>;

// The models, written as on lines 31-36 of each file.
// Values are evaluated in long double from the decimal data (below), derivatives with Jets.
using std::atan;
using std::cos;
using std::exp;
using std::pow;
using std::sin;
using std::sqrt;
template <class T, class X>
using ModelFn = T (*)(const T* b, const X* x);

template <class T, class X> T Misra1a(const T* b, const X* x) { return b[0] * (1.0 - exp(-b[1] * x[0])); }
template <class T, class X> T Chwirut(const T* b, const X* x) { return exp(-b[0] * x[0]) / (b[1] + b[2] * x[0]); }
template <class T, class X> T Lanczos(const T* b, const X* x) {
  return b[0] * exp(-b[1] * x[0]) + b[2] * exp(-b[3] * x[0]) + b[4] * exp(-b[5] * x[0]);
}
template <class T, class X> T Gauss(const T* b, const X* x) {
  const T d1 = x[0] - b[3], d2 = x[0] - b[6];
  return b[0] * exp(-b[1] * x[0]) + b[2] * exp(-d1 * d1 / (b[4] * b[4])) +
         b[5] * exp(-d2 * d2 / (b[7] * b[7]));
}
template <class T, class X> T DanWood(const T* b, const X* x) { return b[0] * pow(x[0], b[1]); }
template <class T, class X> T Misra1b(const T* b, const X* x) {
  const T u = 1.0 + b[1] * x[0] / 2.0;
  return b[0] * (1.0 - 1.0 / (u * u));
}
template <class T, class X> T Kirby2(const T* b, const X* x) {
  const X t = x[0];
  return (b[0] + b[1] * t + b[2] * t * t) / (1.0 + b[3] * t + b[4] * t * t);
}
template <class T, class X> T Rational33(const T* b, const X* x) {  // Hahn1, Thurber
  const X t = x[0];
  return (b[0] + b[1] * t + b[2] * t * t + b[3] * t * t * t) /
         (1.0 + b[4] * t + b[5] * t * t + b[6] * t * t * t);
}
template <class T, class X> T Nelson(const T* b, const X* x) { return b[0] - b[1] * x[0] * exp(-b[2] * x[1]); }
template <class T, class X> T MGH17(const T* b, const X* x) {
  return b[0] + b[1] * exp(-x[0] * b[3]) + b[2] * exp(-x[0] * b[4]);
}
template <class T, class X> T Misra1c(const T* b, const X* x) { return b[0] * (1.0 - 1.0 / sqrt(1.0 + 2.0 * b[1] * x[0])); }
template <class T, class X> T Misra1d(const T* b, const X* x) { return b[0] * b[1] * x[0] / (1.0 + b[1] * x[0]); }
template <class T, class X> T Roszman1(const T* b, const X* x) {
  // atan, not atan2 (trap 5).
  return b[0] - b[1] * x[0] - atan(b[2] / (x[0] - b[3])) / kPi<X>;
}
template <class T, class X> T ENSO(const T* b, const X* x) {
  const X w = 2 * kPi<X> * x[0];
  return b[0] + b[1] * cos(w / 12) + b[2] * sin(w / 12) + b[4] * cos(w / b[3]) +
         b[5] * sin(w / b[3]) + b[7] * cos(w / b[6]) + b[8] * sin(w / b[6]);
}
template <class T, class X> T MGH09(const T* b, const X* x) {
  const X t = x[0];
  return b[0] * (t * t + t * b[1]) / (t * t + t * b[2] + b[3]);
}
template <class T, class X> T Rat42(const T* b, const X* x) { return b[0] / (1.0 + exp(b[1] - b[2] * x[0])); }
template <class T, class X> T MGH10(const T* b, const X* x) { return b[0] * exp(b[1] / (x[0] + b[2])); }
template <class T, class X> T Eckerle4(const T* b, const X* x) {
  const T z = (x[0] - b[2]) / b[1];
  return (b[0] / b[1]) * exp(-0.5 * z * z);
}
template <class T, class X> T Rat43(const T* b, const X* x) {
  return b[0] / pow(1.0 + exp(b[1] - b[2] * x[0]), 1.0 / b[3]);
}
template <class T, class X> T Bennett5(const T* b, const X* x) { return b[0] * pow(b[1] + x[0], -1.0 / b[2]); }

struct Entry {
  ModelFn<long double, long double> f;
  ModelFn<Jet, double> fj;
};
#define TWISTFIT_NIST(fn) Entry{&fn<long double, long double>, &fn<Jet, double>}

const std::map<std::string, Entry>& Table() {
  static const std::map<std::string, Entry> t = {
      {"Misra1a", TWISTFIT_NIST(Misra1a)},   {"Chwirut2", TWISTFIT_NIST(Chwirut)},
      {"Chwirut1", TWISTFIT_NIST(Chwirut)},  {"Lanczos3", TWISTFIT_NIST(Lanczos)},
      {"Gauss1", TWISTFIT_NIST(Gauss)},      {"Gauss2", TWISTFIT_NIST(Gauss)},
      {"DanWood", TWISTFIT_NIST(DanWood)},   {"Misra1b", TWISTFIT_NIST(Misra1b)},
      {"Kirby2", TWISTFIT_NIST(Kirby2)},     {"Hahn1", TWISTFIT_NIST(Rational33)},
      {"Nelson", TWISTFIT_NIST(Nelson)},     {"MGH17", TWISTFIT_NIST(MGH17)},
      {"Lanczos1", TWISTFIT_NIST(Lanczos)},  {"Lanczos2", TWISTFIT_NIST(Lanczos)},
      {"Gauss3", TWISTFIT_NIST(Gauss)},      {"Misra1c", TWISTFIT_NIST(Misra1c)},
      {"Misra1d", TWISTFIT_NIST(Misra1d)},   {"Roszman1", TWISTFIT_NIST(Roszman1)},
      {"ENSO", TWISTFIT_NIST(ENSO)},         {"MGH09", TWISTFIT_NIST(MGH09)},
      {"Thurber", TWISTFIT_NIST(Rational33)}, {"BoxBOD", TWISTFIT_NIST(Misra1a)},
      {"Rat42", TWISTFIT_NIST(Rat42)},       {"MGH10", TWISTFIT_NIST(MGH10)},
      {"Eckerle4", TWISTFIT_NIST(Eckerle4)}, {"Rat43", TWISTFIT_NIST(Rat43)},
      {"Bennett5", TWISTFIT_NIST(Bennett5)},
  };
  return t;
}

bool ParseDouble(const std::string& tok, double* v) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, *v);
  return ec == std::errc() && ptr == e;
}

std::vector<std::string> Tokens(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> t;
  for (std::string s; is >> s;) t.push_back(s);
  return t;
}

// "... (lines A to B)" -> A, B.
bool LineRange(const std::string& line, int* a, int* b) {
  const auto pos = line.find("(lines");
  if (pos == std::string::npos) return false;
  std::istringstream is(line.substr(pos + 6));
  std::string to;
  is >> *a >> to >> *b;
  return !is.fail() && to == "to";
}

}  // namespace

const std::vector<std::string>& ProblemNames() {
  static const std::vector<std::string> names = {
      // lower difficulty
      "Misra1a", "Chwirut2", "Chwirut1", "Lanczos3", "Gauss1", "Gauss2", "DanWood", "Misra1b",
      // average difficulty
      "Kirby2", "Hahn1", "Nelson", "MGH17", "Lanczos1", "Lanczos2", "Gauss3", "Misra1c",
      "Misra1d", "Roszman1", "ENSO",
      // higher difficulty
      "MGH09", "Thurber", "BoxBOD", "Rat42", "MGH10", "Eckerle4", "Rat43", "Bennett5"};
  return names;
}

std::optional<NistProblem> ReadProblem(const std::string& dir, const std::string& name,
                                       std::string* error) {
  const std::string path = dir + "/" + name + ".dat";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open";
    return std::nullopt;
  }
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.pop_back();
    lines.push_back(l);
  }
  auto fail = [&](std::size_t line, const std::string& what) {
    *error = path + ":" + std::to_string(line) + ": " + what;
    return std::nullopt;
  };
  if (lines.size() < 61) return fail(lines.size(), "file too short");
  NistProblem np;
  np.name = name;
  int a, b, c, d, e, f;
  if (!LineRange(lines[4], &a, &b)) return fail(5, "expected 'Starting Values (lines A to B)'");
  if (!LineRange(lines[5], &c, &d)) return fail(6, "expected 'Certified Values (lines A to C)'");
  if (!LineRange(lines[6], &e, &f)) return fail(7, "expected 'Data (lines D to E)'");
  np.p = b - a + 1;
  for (int k = a; k <= b; ++k) {
    const auto t = Tokens(lines[k - 1]);
    if (t.size() != 6 || t[1] != "=") return fail(k, "expected 'bK = start1 start2 value sd'");
    double v[4];
    for (int q = 0; q < 4; ++q)
      if (!ParseDouble(t[2 + q], &v[q])) return fail(k, "bad number '" + t[2 + q] + "'");
    np.start1.push_back(v[0]);
    np.start2.push_back(v[1]);
    np.certified.push_back(v[2]);
    np.certified_sd.push_back(v[3]);
  }
  auto labelled = [&](const std::string& label, double* v) {
    for (std::size_t k = 0; k < 60; ++k) {
      if (lines[k].find(label) == std::string::npos) continue;
      const auto t = Tokens(lines[k].substr(lines[k].find(label) + label.size()));
      return !t.empty() && ParseDouble(t[0], v);
    }
    return false;
  };
  double dof = 0, nobs = 0;
  if (!labelled("Residual Sum of Squares:", &np.certified_rss) ||
      !labelled("Residual Standard Deviation:", &np.certified_rsd) ||
      !labelled("Degrees of Freedom:", &dof) || !labelled("Number of Observations:", &nobs))
    return fail(0, "missing one of the RSS / RSD / dof / n labels");
  np.file_dof = static_cast<int>(dof);
  for (int k = e; k <= f; ++k) {
    if (k > static_cast<int>(lines.size())) return fail(k, "data line missing");
    const auto t = Tokens(lines[k - 1]);
    if (t.size() < 2) return fail(k, "expected 'y x...'");
    std::vector<double> row;
    std::vector<long double> row_ld;
    double yv;
    if (!ParseDouble(t[0], &yv)) return fail(k, "bad number '" + t[0] + "'");
    for (std::size_t q = 1; q < t.size(); ++q) {
      double xv;
      if (!ParseDouble(t[q], &xv)) return fail(k, "bad number '" + t[q] + "'");
      row.push_back(xv);
      row_ld.push_back(std::strtold(t[q].c_str(), nullptr));
    }
    np.y.push_back(yv);
    np.x.push_back(row);
    np.y_ld.push_back(std::strtold(t[0].c_str(), nullptr));
    np.x_ld.push_back(row_ld);
  }
  np.n = static_cast<int>(np.y.size());
  if (np.n != static_cast<int>(nobs))
    return fail(0, "read " + std::to_string(np.n) + " observations, the file says " +
                       std::to_string(static_cast<int>(nobs)));
  if (Table().count(name) == 0) return fail(0, "no model for problem '" + name + "'");
  return np;
}

Problem MakeProblem(const NistProblem& np, int start) {
  const Entry entry = Table().at(np.name);
  auto data = std::make_shared<NistProblem>(np);
  const bool log_y = np.name == "Nelson";
  auto obs = std::make_shared<std::vector<long double>>(np.y_ld);
  if (log_y)
    for (long double& v : *obs) v = std::log(v);
  Problem pb;
  pb.model.num_params = np.p;
  pb.model.num_residuals = np.n;
  pb.model.eval = [data, obs, entry](const double* b, double* r, double* jac) {
    const int p = data->p;
    long double bl[kMaxParams];
    for (int j = 0; j < p; ++j) bl[j] = b[j];
    for (int i = 0; i < data->n; ++i)
      r[i] = static_cast<double>((*obs)[i] - entry.f(bl, data->x_ld[i].data()));
    if (jac == nullptr) return true;
    Jet bj[kMaxParams];
    for (int j = 0; j < p; ++j) bj[j] = Jet(b[j], j);
    for (int i = 0; i < data->n; ++i) {
      const Jet f = entry.fj(bj, data->x[i].data());
      for (int j = 0; j < p; ++j) jac[j * data->n + i] = -f.v[j];
    }
    return true;
  };
  const std::vector<double>& s = start == 1 ? np.start1 : np.start2;
  for (int j = 0; j < np.p; ++j) {
    ParameterSpec ps;
    ps.name = "b" + std::to_string(j + 1);
    ps.start = s[j];
    pb.parameters.push_back(ps);
  }
  for (long double v : *obs) pb.observations.push_back(static_cast<double>(v));
  return pb;
}

double Lre(double x, double c) {
  if (!std::isfinite(x)) return 0;
  if (x == c) return 11;
  const double rel = c != 0 ? std::abs(x - c) / std::abs(c) : std::abs(x);
  return std::clamp(-std::log10(rel), 0.0, 11.0);
}

}  // namespace twistfit::fit::nist
