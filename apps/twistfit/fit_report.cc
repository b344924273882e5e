#include "fit_report.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "twistfit/common/format.h"

namespace twistfit::cli {
namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string Unit(const std::string& name) {
  const std::string base = name.substr(0, name.find('_'));
  if (base == "G") return "Pa";
  if (base == "eta") return "Pa.s";
  if (base == "a") return "m";
  return "-";
}

void Row(std::string& out, const std::string& name, const std::string& value, const std::string& interval,
         const std::string& unit, const std::string& status) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "  %-28s %-13s %-29s %-9s %s\n", name.c_str(), value.c_str(), interval.c_str(),
                unit.c_str(), status.c_str());
  out += buf;
}

}  // namespace

std::string FitReportTable(const analysis::TorsionFitResult& r, const std::vector<analysis::TorsionTest>& tests) {
  std::string out;
  const auto& c = r.core;
  out += "twistfit fit: " + std::to_string(tests.size()) + " test(s), " + std::to_string(c.n) + " points on the loading branch";
  out += "\n  status: " + r.status + "\n";
  out += "  model:  " + r.model_name + " (" + std::string(model::EvaluatorName(r.evaluator)) + " master curve)\n";
  out += "  why:    " + r.model_reason + "\n\n";
  const int level = static_cast<int>(std::lround(c.confidence_level * 100));
  Row(out, "parameter", "value", std::to_string(level) + "% interval", "unit", "status");
  const bool not_id = r.a_reference.has_value();
  for (const auto& p : c.parameters) {
    const std::string base = p.name.substr(0, p.name.find('_'));
    const bool nid = not_id && (base == "mu" || base == "G" || base == "eta" || base == "a");
    std::string interval = "-";
    if (nid) {
      interval = "not identifiable";
      for (const auto& rg : r.ranges)
        if (rg.name == base) interval = "range [" + Num(rg.lo) + ", " + Num(rg.hi) + "]";
    } else if (p.ci) {
      interval = "[" + Num(p.ci->lower) + ", " + Num(p.ci->upper) + "]" + (p.ci->one_sided ? " 1-sided" : "");
    }
    std::string status = fit::ToString(p.status);
    if (p.ci_method != fit::IntervalKind::kNone && !nid) status += ", " + std::string(fit::ToString(p.ci_method));
    if (nid && base == "a") status = "held at a_ref";
    Row(out, p.name, Num(p.value), interval, Unit(p.name), status);
  }
  out += "\n";
  Row(out, "derived", "value", std::to_string(level) + "% interval", "unit", "");
  const struct {
    const char* name;
    const analysis::DerivedQuantity* q;
    const char* unit;
  } dq[] = {{"torque_max (3pi mu P a/16)", &r.torque_max, "N.m"},
            {"stiffness0 (16 G a^3/3)", &r.stiffness0, "N.m/rad"},
            {"time_constant (eta/G)", &r.time_constant, "s"}};
  for (const auto& d : dq) {
    const std::string interval = d.q->ci ? "[" + Num(d.q->ci->lower) + ", " + Num(d.q->ci->upper) + "]" : "-";
    Row(out, d.name, Num(d.q->value), interval, d.unit, d.q->note);
  }
  out += "\n  SSE " + Num(c.sse) + "   sigma " + Num(c.sigma) + " N.m";
  if (c.r2) out += "   R^2 " + Num(*c.r2);
  if (c.aicc) out += "   AICc " + Num(*c.aicc);
  out += "   BIC " + Num(c.bic) + "   n " + std::to_string(c.n) + "   dof " + std::to_string(c.dof) + "\n";
  const auto& d = c.residual_diagnostics;
  out += "  residuals: Durbin-Watson " + Num(d.durbin_watson) + ", lag-1 autocorrelation " + Num(d.lag1_autocorrelation);
  out += d.correction == "none" ? ", intervals uncorrected\n"
                                : ", intervals corrected (" + d.correction + ", n_eff " + Num(d.effective_n) + ")\n";
  if (!r.warnings.empty()) {
    out += "\n  warnings:\n";
    for (const auto& w : r.warnings) out += "  - " + w + "\n";
  }
  return out;
}

void WriteFitPlot(const std::string& svg_path, const analysis::TorsionFitResult& r) {
  namespace fs = std::filesystem;
  const std::string base = (fs::temp_directory_path() / ("twistfit_plot_" + std::to_string(::getpid()))).string();
  const std::string data = base + ".dat", script = base + ".gp";
  const std::string tmp_svg = svg_path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream d(data);
    // One block per test (a blank line between), so that curves of a joint fit are not joined.
    std::size_t i = 0;
    for (const std::size_t count : r.points_per_test) {
      for (std::size_t k = 0; k < count && i < r.fitted.size(); ++k, ++i)
        d << FormatDouble(r.fitted_beta[i]) << ' ' << FormatDouble(r.fitted_torque[i] * 1e3) << ' '
          << FormatDouble(r.fitted[i] * 1e3) << ' ' << FormatDouble((r.fitted_torque[i] - r.fitted[i]) * 1e3) << '\n';
      d << '\n';
    }
    std::ofstream g(script);
    g << "set terminal svg size 900,700 dynamic font 'sans,12'\n"
      << "set output '" << tmp_svg << "'\n"
      << "set multiplot layout 2,1 title 'twistfit: " << r.model_name << " model, status " << r.status << "'\n"
      << "set size 1,0.68\nset origin 0,0.32\nset ylabel 'torque (mN.m)'\nset key bottom right\nset grid\n"
      << "plot '" << data << "' using 1:2 with points pt 7 ps 0.4 lc rgb '#555555' title 'data', "
      << "'' using 1:3 with lines lw 2 lc rgb '#d62728' title 'fit'\n"
      << "set size 1,0.32\nset origin 0,0\nset xlabel 'twist angle (rad)'\nset ylabel 'residual (mN.m)'\n"
      << "plot '" << data << "' using 1:4 with points pt 7 ps 0.3 lc rgb '#1f77b4' notitle, 0 with lines lc rgb 'black' notitle\n"
      << "unset multiplot\n";
  }
  const std::string cmd = "gnuplot '" + script + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string msg;
  if (p) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) msg += buf;
  }
  const int rc = p ? pclose(p) : -1;
  fs::remove(data);
  fs::remove(script);
  std::error_code ec;
  if (rc != 0 || !fs::exists(tmp_svg)) {
    fs::remove(tmp_svg, ec);
    throw std::runtime_error("--plot " + svg_path + ": gnuplot failed (is gnuplot installed?): " + msg);
  }
  fs::rename(tmp_svg, svg_path, ec);
  if (ec) {
    fs::remove(tmp_svg);
    throw std::runtime_error("--plot " + svg_path + ": cannot write: " + ec.message());
  }
}

}  // namespace twistfit::cli
