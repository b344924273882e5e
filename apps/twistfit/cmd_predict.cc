// twistfit predict — the model on a grid of twist angles (../shared/docs/cli.md, "predict").
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "twistfit/common/error.h"
#include "twistfit/common/format.h"
#include "twistfit/common/format_writer.h"
#include "twistfit/common/names.h"
#include "twistfit/model/torsion.h"

namespace twistfit::cli {
namespace {

struct PredictOptions {
  QuantityOption mu{"", Dimension::kDimensionless, "mu"};
  QuantityOption G{"", Dimension::kPressure, "G"};
  QuantityOption eta{"0", Dimension::kViscosity, "eta"};
  QuantityOption a{"", Dimension::kLength, "a"};
  QuantityOption P{"", Dimension::kForce, "P"};
  QuantityOption omega{"0", Dimension::kAngularVelocity, "omega"};
  std::string beta_range;
  std::string beta_list;
  std::string evaluator{model::EvaluatorName(model::kDefaultEvaluator)};
  std::string output;
};

// The twist grid: --beta LO:HI:N, computed point by point (a 1e8-point grid costs no memory),
// or the --beta-list values.
struct BetaGrid {
  double lo = 0, hi = 0;
  std::size_t n = 0;
  std::vector<double> list;  // --beta-list (then n = list.size())
  // lo + (hi - lo) i/(N-1), with both ends exact.
  double at(std::size_t i) const {
    if (!list.empty()) return list[i];
    return n == 1 ? lo : (i == n - 1 ? hi : lo + (hi - lo) * (static_cast<double>(i) / static_cast<double>(n - 1)));
  }
};

// "LO:HI:N" (N points, inclusive; each bound may carry an angle unit) -> the grid.
BetaGrid ParseBetaRange(const std::string& text) {
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  if (c2 == std::string::npos)
    throw UsageError("--beta: expected LO:HI:N (for example 0:0.2:101), found \"" + text + "\"");
  BetaGrid g;
  g.lo = ParseQuantity(text.substr(0, c1), Dimension::kAngle, "beta");
  g.hi = ParseQuantity(text.substr(c1 + 1, c2 - c1 - 1), Dimension::kAngle, "beta");
  const std::string ns = text.substr(c2 + 1);
  long long n = 0;
  const auto res = std::from_chars(ns.data(), ns.data() + ns.size(), n);
  if (res.ec != std::errc() || res.ptr != ns.data() + ns.size() || n < 1 || n > 100000000)
    throw UsageError("--beta: N must be a whole number from 1 to 100000000, found \"" + ns + "\"");
  g.n = static_cast<std::size_t>(n);
  return g;
}

BetaGrid ParseBetaList(const std::string& text) {
  BetaGrid g;
  for (std::string_view item : SplitList(text)) g.list.push_back(ParseQuantity(item, Dimension::kAngle, "beta-list"));
  g.n = g.list.size();
  return g;
}

void RequirePositive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v))
    throw UsageError(std::string("--") + name + ": must be positive and finite, found " + FormatDouble(v));
}

int RunPredict(const PredictOptions& o) {
  CheckOutputPaths({{"-o", o.output}});
  model::Params p;
  p.mu = o.mu.si();
  p.G = o.G.si();
  p.eta = o.eta.si();
  p.a = o.a.si();
  const double P = o.P.si();
  const double omega = o.omega.si();
  RequirePositive(p.mu, "mu");
  RequirePositive(p.G, "G");
  RequirePositive(p.a, "a");
  if (!(p.eta >= 0) || !std::isfinite(p.eta)) throw UsageError("--eta: must be >= 0 and finite");
  if (!(P >= 0) || !std::isfinite(P)) throw UsageError("--P: must be >= 0 and finite");
  if (!std::isfinite(omega)) throw UsageError("--omega: must be finite");
  const auto ev = ParseName<model::Evaluator>(model::kEvaluators, o.evaluator, "evaluator");
  if (o.beta_range.empty() == o.beta_list.empty())
    throw UsageError("give exactly one of --beta LO:HI:N and --beta-list v1,v2,...");
  const BetaGrid beta = o.beta_range.empty() ? ParseBetaList(o.beta_list) : ParseBetaRange(o.beta_range);

  // Rows stream out in blocks (format_writer.h): memory does not grow with the grid.
  BlockWriter out(o.output);
  out.Put("beta_rad,omega_rad_s,torque_Nm,torque_elastic_Nm,torque_viscous_Nm,stiffness_Nm_per_rad,stick_ratio\n");
  constexpr std::size_t kRowBytes = 7 * (kFormatDoubleChars + 1);  // 7 cells, their commas, the newline
  constexpr std::size_t kRows = RowMemo::kBlockRows;  // rows formatted together (a column's numbers at once)
  static_assert(kRows * kRowBytes <= BlockWriter::kBlockBytes);
  RowMemo memo;  // omega (and a saturated torque, ...) repeats from the row before: copied, not formatted
  std::size_t invalid = 0;
  double first_invalid = NAN;
  double block[7 * kRows];  // column-major: cell j of row r at block[j * kRows + r]
  for (std::size_t i = 0; i < beta.n; i += kRows) {
    const std::size_t rows = std::min(kRows, beta.n - i);
    for (std::size_t r = 0; r < rows; ++r) {
      const double b = beta.at(i + r);
      const model::Moment m = model::TwistMoment(p, P, b, omega, ev);
      if (!m.valid && invalid++ == 0) first_invalid = b;
      const double cells[] = {b, omega, m.total, m.elastic, m.viscous, m.stiffness, m.stick_ratio};
      for (std::size_t j = 0; j < 7; ++j) block[j * kRows + r] = cells[j];
    }
    out.Done(FormatRowBlockTo(out.Room(kRows * kRowBytes), block, rows, 7, memo));
  }
  out.Commit();
  if (invalid > 0) {
    std::fprintf(stderr,
                 "twistfit predict: warning: %zu of %zu points are outside the validity of the '%s' "
                 "evaluator (first at beta = %s rad)%s\n",
                 invalid, beta.n, o.evaluator.c_str(), FormatHuman(first_invalid).c_str(),
                 ev == model::Evaluator::kSeries ? ": the two-term series has no stick radius beyond x = 33/128"
                                                  : ": the seed's route does not converge there");
  }
  return 0;
}

}  // namespace

void SetupPredict(CLI::App* sub, int* exit_code) {
  auto opt = std::make_shared<PredictOptions>();
  sub->add_option("--mu", opt->mu.text, "Friction coefficient")->required();
  sub->add_option("--G", opt->G.text, "Effective shear modulus of the pair (e.g. 3.42MPa)")->required();
  sub->add_option("--eta", opt->eta.text, "Effective viscosity (e.g. 6658Pa.s)")->capture_default_str();
  sub->add_option("--a", opt->a.text, "Contact radius (e.g. 5mm)")->required();
  sub->add_option("--P", opt->P.text, "Normal force (e.g. 20.05N)")->required();
  sub->add_option("--omega", opt->omega.text, "Constant twist rate (e.g. 0.1rad/s)")->capture_default_str();
  sub->add_option("--beta", opt->beta_range, "Twist grid LO:HI:N (N points, inclusive; rad or with unit)");
  sub->add_option("--beta-list", opt->beta_list, "Twist angles v1,v2,... (rad or with unit)");
  sub->add_option("--evaluator", opt->evaluator, "Master-curve evaluator: " + JoinNames<model::Evaluator>(model::kEvaluators, "|"))
      ->capture_default_str();
  sub->add_option("-o,--output", opt->output, "Write the CSV here instead of stdout (atomically)");
  sub->callback([opt, exit_code] { *exit_code = RunPredict(*opt); });
}

}  // namespace twistfit::cli
