// The `fit` table (fit_report.h).
#include "fit_report.h"

#include <cmath>
#include <cstdio>

#include "twistfit/analysis/parameters.h"
#include "twistfit/analysis/torsion_report.h"
#include "twistfit/common/format.h"

namespace twistfit::cli {
namespace {

std::string ReportNum(double v) { return FormatSignificant(v, 6); }

// The SI unit of a parameter (parameters.h); "-" for mu and the nuisance parameters.
std::string Unit(const std::string& name) {
  const analysis::ParameterInfo* p = analysis::BaseParameterOf(name);
  return p && !p->unit.empty() ? std::string(p->unit) : "-";
}

void Row(std::string& out, const std::string& name, const std::string& value, const std::string& interval,
         const std::string& rel, const std::string& unit, const std::string& status) {
  char buf[320];
  std::snprintf(buf, sizeof buf, "  %-28s %-13s %-29s %-8s %-9s %s\n", name.c_str(), value.c_str(), interval.c_str(),
                rel.c_str(), unit.c_str(), status.c_str());
  out += buf;
}

// The relative standard uncertainty 100 se/|value|, two digits ("0.019%"); "-" without one.
std::string RelativeSe(const std::optional<double>& se, double value) {
  if (!se || !(value != 0) || !std::isfinite(*se / value)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g%%", 100 * *se / std::fabs(value));
  return buf;
}

// The correlation matrix of the free parameters, three decimals (nothing for fewer than two).
std::string CorrelationTable(const fit::FitResult& c) {
  const analysis::Correlation k = analysis::FreeParameterCorrelation(c);
  const std::size_t m = k.names.size();
  if (m < 2) return "";
  std::string out = "\n  correlation of the free parameters\n  " + std::string(12, ' ');
  char buf[64];
  for (const auto& n : k.names) std::snprintf(buf, sizeof buf, " %9.9s", n.c_str()), out += buf;
  for (std::size_t i = 0; i < m; ++i) {
    std::snprintf(buf, sizeof buf, "\n  %-12.12s", k.names[i].c_str());
    out += buf;
    for (std::size_t j = 0; j < m; ++j) std::snprintf(buf, sizeof buf, " %9.3f", k.matrix[i * m + j]), out += buf;
  }
  return out + "\n";
}

// "  bootstrap: N replicates, residual resampling" when bootstrap intervals were computed.
std::string BootstrapLine(const analysis::TorsionFitResult& r, const analysis::TorsionFitOptions& o) {
  for (const auto& p : r.core.parameters) {
    if (p.ci_method == fit::IntervalKind::kBootstrapResidual)
      return "  bootstrap: " + std::to_string(o.engine.bootstrap_samples) + " replicates, residual resampling\n";
    if (p.ci_method == fit::IntervalKind::kBootstrapBlock)
      return "  bootstrap: " + std::to_string(o.engine.bootstrap_samples) + " replicates, moving blocks of " +
             std::to_string(r.core.residual_diagnostics.block_length) + " residuals\n";
  }
  return "";
}

}  // namespace

std::string FitReportTable(const analysis::TorsionFitResult& r, const std::vector<analysis::TorsionTest>& tests,
                           const analysis::TorsionFitOptions& o) {
  std::string out;
  const auto& c = r.core;
  out += "twistfit fit: " + std::to_string(tests.size()) + " test(s), " + std::to_string(c.n) + " points on the loading branch";
  out += "\n  status: " + std::string(analysis::ToString(r.status)) + "\n";
  out += "  model:  " + r.model_name + " (" + std::string(model::EvaluatorName(r.evaluator)) + " master curve)\n";
  out += "  why:    " + r.model_reason + "\n\n";
  const int level = static_cast<int>(std::lround(c.confidence_level * 100));
  Row(out, "parameter", "value", std::to_string(level) + "% interval", "rel. se", "unit", "status");
  const bool not_id = r.a_reference.has_value();
  for (const auto& p : c.parameters) {
    const std::string base = p.name.substr(0, p.name.find('_'));
    const bool nid = not_id && analysis::FindParameter(base) != nullptr;
    std::string interval = "-";
    if (nid) {
      interval = "not identifiable";
      for (const auto& rg : r.ranges)
        if (rg.name == base) interval = "range [" + ReportNum(rg.lo) + ", " + ReportNum(rg.hi) + "]";
    } else if (p.ci) {
      interval = "[" + ReportNum(p.ci->lower) + ", " + ReportNum(p.ci->upper) + "]" + (p.ci->one_sided ? " 1-sided" : "");
    } else {
      for (const auto& rg : r.ranges)  // Hertz with E* from G: the range along the null direction
        if (rg.name == p.name) interval = "range [" + ReportNum(rg.lo) + ", " + ReportNum(rg.hi) + "]";
    }
    if (const auto* nd = r.FindNotDetermined(p.name)) {  // no interval (a dropped term: no value)
      Row(out, p.name, nd->has_value ? ReportNum(p.value) : "-", "not determined", "-", Unit(p.name), "not determined");
      continue;
    }
    std::string status = fit::ToString(p.status);
    if (p.ci_method != fit::IntervalKind::kNone && !nid) status += ", " + std::string(fit::ToString(p.ci_method));
    if (nid && base == "a") status = "held at a_ref";
    Row(out, p.name, ReportNum(p.value), interval, nid ? "-" : RelativeSe(p.standard_error, p.value), Unit(p.name), status);
  }
  if (const auto& a = r.hertz_a) {  // a from Hertz with E* given
    const std::string interval = a->ci ? "[" + ReportNum(a->ci->lower) + ", " + ReportNum(a->ci->upper) + "]" : "-";
    Row(out, "a", ReportNum(a->value), interval, RelativeSe(a->standard_error, a->value), "m", "derived (Hertz)");
  }
  out += "\n";
  Row(out, "derived", "value", std::to_string(level) + "% interval", "rel. se", "unit", "");
  const struct {
    const char* name;
    const analysis::DerivedQuantity* q;
    const char* unit;
  } dq[] = {{"torque_max (3pi mu P a/16)", &r.torque_max, "N.m"},
            {"stiffness0 (16 G a^3/3)", &r.stiffness0, "N.m/rad"},
            {"time_constant (eta/G)", &r.time_constant, "s"}};
  auto row = [&](const std::string& name, const analysis::DerivedQuantity& q, const char* unit, const std::string& note) {
    const std::string interval = q.ci ? "[" + ReportNum(q.ci->lower) + ", " + ReportNum(q.ci->upper) + "]" : "-";
    Row(out, name, std::isfinite(q.value) ? ReportNum(q.value) : "-", interval, RelativeSe(q.standard_error, q.value), unit, note);
  };
  if (r.derived_per_test.empty()) {
    for (const auto& d : dq) row(d.name, *d.q, d.unit, d.q->note);
  } else {  // a joint fit with per-test parameters: each test's own quantities
    for (const auto& t : r.derived_per_test) {
      const std::string k = ", test " + std::to_string(t.test + 1);
      row("torque_max" + k, t.torque_max, "N.m", t.torque_max.note);
      row("stiffness0" + k, t.stiffness0, "N.m/rad", t.stiffness0.note);
      row("time_constant" + k, t.time_constant, "s", t.time_constant.note);
    }
  }
  out += CorrelationTable(c);
  out += "\n  SSE " + ReportNum(c.sse) + "   sigma " + ReportNum(c.sigma) + " N.m";
  if (c.r2) out += "   R^2 " + ReportNum(*c.r2);
  if (c.aicc) out += "   AICc " + ReportNum(*c.aicc);
  out += "   BIC " + ReportNum(c.bic) + "   n " + std::to_string(c.n) + "   dof " + std::to_string(c.dof) + "\n";
  const auto& d = c.residual_diagnostics;
  out += "  residuals: Durbin-Watson " + ReportNum(d.durbin_watson) + ", lag-1 autocorrelation " + ReportNum(d.lag1_autocorrelation);
  out += d.correction == fit::Correction::kNone
             ? ", intervals uncorrected\n"
             : ", intervals corrected (" + std::string(fit::ToString(d.correction)) + ", n_eff " + ReportNum(d.effective_n) + ")\n";
  out += BootstrapLine(r, o);
  for (const auto& nd : r.not_determined)
    if (!nd.has_value) out += "  " + nd.name + " not determined: " + nd.reason + "\n";
  if (!r.warnings.empty()) {
    out += "\n  warnings:\n";
    for (const auto& w : r.warnings) out += "  - " + w + "\n";
  }
  return out;
}

}  // namespace twistfit::cli
