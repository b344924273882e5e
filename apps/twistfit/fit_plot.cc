// The `fit --plot` figure: data, fitted curves and residuals against twist and time (fit_plot.h).
#include "fit_plot.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <stdexcept>

#include "fit_report.h"
#include "twistfit/analysis/parameters.h"
#include "twistfit/common/format.h"

namespace twistfit::cli {
namespace {

// Tableau 10: distinct for up to ten tests, then it repeats.
constexpr const char* kColours[] = {"1f77b4", "d62728", "2ca02c", "9467bd", "ff7f0e",
                                    "8c564b", "e377c2", "17becf", "7f7f7f", "bcbd22"};

std::string PlotNum(double v) { return FormatSignificant(v, 5); }

// Single-quoted gnuplot string: a quote is doubled, nothing else is special.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string Colour(std::size_t k, bool faded) {
  return std::string("rgb '#") + (faded ? "60" : "") + kColours[k % std::size(kColours)] + "'";
}

// The display unit of a parameter: (factor from SI, unit).
// The base parameters' report units come from the parameter table (parameters.h).
std::pair<double, std::string> DisplayUnit(const std::string& name) {
  if (const analysis::ParameterInfo* p = analysis::BaseParameterOf(name))
    return {p->report_factor, p->report_unit.empty() ? "" : " " + std::string(p->report_unit)};
  if (name.substr(0, name.find('_')) == "torque0") return {1e3, " mN.m"};
  return {1, ""};
}

// "NAME value [lo, hi] unit", or why there is no interval. `r` says whether mu, G, eta are
// identifiable (a_reference) and gives their ranges over --a-bounds.
std::string ParameterText(const fit::ParameterResult& p, const analysis::TorsionFitResult& r) {
  const auto [f, unit] = DisplayUnit(p.name);
  const std::string base = p.name.substr(0, p.name.find('_'));
  if (const auto* nd = r.FindNotDetermined(p.name))  // no value or no interval: said so
    return p.name + (nd->has_value ? " " + PlotNum(p.value * f) + unit : std::string()) + " (not determined)";
  std::string s = p.name + " " + PlotNum(p.value * f);
  if (r.a_reference && base == "a") return s + unit + " (the reference radius: a is not determined)";
  if (r.a_reference && base != "torque0") {
    for (const auto& rg : r.ranges)
      if (rg.name == base) return s + unit + " (not identifiable; " + PlotNum(rg.lo * f) + " to " + PlotNum(rg.hi * f) + " over --a-bounds)";
    return s + unit + " (not identifiable)";
  }
  if (p.ci)
    return s + " [" + PlotNum(p.ci->lower * f) + ", " + PlotNum(p.ci->upper * f) + "]" + unit + (p.ci->one_sided ? " (1-sided)" : "");
  return s + unit + " (" + fit::ToString(p.status) + ")";
}

// Joins items into lines of at most `width` characters, the first one starting with `head`.
std::vector<std::string> Wrap(const std::string& head, const std::vector<std::string>& items, std::size_t width) {
  std::vector<std::string> lines{head};
  for (const auto& it : items) {
    if (lines.back().size() > head.size() && lines.back().size() + 3 + it.size() > width) lines.push_back("    ");
    lines.back() += (lines.back().size() > head.size() && lines.back() != "    " ? "   " : "") + it;
  }
  return lines;
}

// The time (or point number) of each fitted point of test t: the fitted points are a subsequence
// of the test's rows from `first` on, matched by torque (copied exactly) and twist (beta0 + dbeta
// rounds). Empty when a point cannot be matched.
std::vector<double> FittedTimes(const analysis::TorsionTest& t, const std::vector<double>& x, std::size_t first,
                                const double* beta, const double* torque, std::size_t count) {
  std::vector<double> out;
  std::size_t i = first;
  for (std::size_t k = 0; k < count; ++k, ++i) {
    while (i < t.torque_Nm.size() &&
           !(t.torque_Nm[i] == torque[k] && std::fabs(t.beta_rad[i] - beta[k]) <= 1e-9 * (1 + std::fabs(beta[k]))))
      ++i;
    if (i >= t.torque_Nm.size()) return {};
    out.push_back(x[i]);
  }
  return out;
}

std::vector<std::string> Caption(const analysis::TorsionFitResult& r, const std::vector<PlotSeries>& series) {
  const auto& c = r.core;
  std::vector<std::string> data;
  for (std::size_t t = 0; t < series.size(); ++t) {
    std::size_t n = 0;
    for (const auto& b : series[t].branches) n += b.beta.size();
    data.push_back((series.size() > 1 ? std::to_string(t + 1) + ": " : "") + series[t].label + " (" + std::to_string(n) +
                   (n < series[t].all_torque.size() ? " of " + std::to_string(series[t].all_torque.size()) : "") +
                   " points fitted" + (t < r.branches.size() ? ", " + std::string(analysis::ToString(r.branches[t].kind)) + " branch" : "") + ")");
  }
  std::vector<std::string> lines = Wrap("data: ", data, 150);
  std::vector<std::string> params;
  for (const auto& p : c.parameters) params.push_back(ParameterText(p, r));
  const int level = static_cast<int>(std::lround(c.confidence_level * 100));
  if (r.a_reference && r.torque_max.ci)
    params.push_back("torque_max " + PlotNum(r.torque_max.value * 1e3) + " [" + PlotNum(r.torque_max.ci->lower * 1e3) + ", " +
                     PlotNum(r.torque_max.ci->upper * 1e3) + "] mN.m");
  for (const auto& l : Wrap(std::to_string(level) + "% intervals: ", params, 150)) lines.push_back(l);
  std::string fit = "sigma " + PlotNum(c.sigma * 1e3) + " mN.m (dashed: +/-2 sigma)";
  if (c.r2) fit += "   R^2 " + PlotNum(*c.r2);
  fit += "   residual lag-1 autocorrelation " + PlotNum(c.residual_diagnostics.lag1_autocorrelation) +
         (c.residual_diagnostics.autocorrelated ? " (significant: a misfit, or correlated noise)" : "") + "   n " +
         std::to_string(c.n) + "   model " + r.model_name;
  lines.push_back(fit);
  if (!r.warnings.empty())
    lines.push_back(std::to_string(r.warnings.size()) + " warning(s), see the table: " +
                    r.warnings.front().substr(0, 110) + (r.warnings.front().size() > 110 ? "..." : ""));
  return lines;
}

std::string Labels(const std::vector<analysis::TorsionTest>& tests, std::size_t t) {
  std::map<std::string, int> per_file;
  for (const auto& x : tests) ++per_file[x.file];
  const auto& x = tests[t];
  if (x.file.empty()) return x.source;
  std::string s = std::filesystem::path(x.file).filename().string();
  if (per_file[x.file] > 1) s += " step " + std::to_string(x.step_index);
  return s;
}

// The datablocks of test k: $Pk fitted points (beta, torque, fitted, residual, time), $Lk the fitted
// curve in twist order per branch (a blank line between branches), $Wk the whole test (time, torque).
void DataBlocks(std::string& g, const PlotSeries& s, std::size_t k) {
  const std::string n = std::to_string(k + 1);
  g += "$P" + n + " << EOD\n";
  for (const auto& b : s.branches)
    for (std::size_t i = 0; i < b.beta.size(); ++i)
      g += FormatDouble(b.beta[i]) + ' ' + FormatDouble(b.torque[i]) + ' ' + FormatDouble(b.fitted[i]) + ' ' +
           FormatDouble(b.torque[i] - b.fitted[i]) + ' ' + (b.time.empty() ? "NaN" : FormatDouble(b.time[i])) + '\n';
  g += "EOD\n$L" + n + " << EOD\n";
  for (const auto& b : s.branches) {
    std::vector<std::size_t> order(b.beta.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return b.beta[i] < b.beta[j]; });
    for (const std::size_t i : order) g += FormatDouble(b.beta[i]) + ' ' + FormatDouble(b.fitted[i]) + '\n';
    g += '\n';
  }
  g += "EOD\n$W" + n + " << EOD\n";
  for (std::size_t i = 0; i < s.all_time.size(); ++i) g += FormatDouble(s.all_time[i]) + ' ' + FormatDouble(s.all_torque[i]) + '\n';
  g += "EOD\n";
}

// One panel's frame at screen coordinates. The residual panel (the one with the x label) shares
// its data panel's lmargin/rmargin and takes its x range (writeback/restore): the axes line up.
std::string Frame(double left, double right, double bottom, double top, bool x_axis_labelled, const std::string& xlabel,
                  const std::string& ylabel) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "set lmargin at screen %.3f\nset rmargin at screen %.3f\nset bmargin at screen %.3f\nset tmargin at screen %.3f\n",
                left, right, bottom, top);
  std::string g = buf;
  g += x_axis_labelled ? "set xrange restore\nset format x '% h'\nset xlabel " + Quote(xlabel) + "\n"
                       : "set xrange [*:*] writeback\nset format x ''\nunset xlabel\n";
  return g + "set ylabel " + Quote(ylabel) + "\n";
}

// The four panels: torque and residuals against twist (left) and against time (right).
std::string Panels(const FitPlot& p) {
  const bool single = p.series.size() == 1;
  auto data_colour = [&](std::size_t k) { return single ? std::string("rgb '#60404040'") : Colour(k, true); };
  auto line_colour = [&](std::size_t k) { return single ? std::string("rgb '#d62728'") : Colour(k, false); };
  std::string g;
  const std::string sig = FormatDouble(2 * p.sigma_mNm);
  const std::string band = ", " + sig + " with lines dt 2 lc rgb '#888888' notitle, -" + sig +
                           " with lines dt 2 lc rgb '#888888' notitle, 0 with lines lc rgb 'black' notitle\n";
  // Torque against twist, with the legend.
  g += Frame(0.07, 0.56, 0.45, 0.91, false, "", "torque (mN.m)") + "set key bottom right opaque box\nplot ";
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const std::string n = std::to_string(k + 1);
    const std::string label = single ? "data" : n + ": " + p.series[k].label;
    g += std::string(k ? ", " : "") + "$P" + n + " using 1:2 with points pt 7 ps 0.35 lc " + data_colour(k) + " title " +
         Quote(label) + ", $L" + n + " using 1:2 with lines lw 2 lc " + line_colour(k) + " title " +
         Quote(single ? "fit" : "fit " + n);
  }
  g += "\nunset label\n";  // the caption is drawn once
  // Residuals against twist.
  g += Frame(0.07, 0.56, 0.23, 0.43, true, "twist angle (rad)", "residual (mN.m)") + "unset key\nplot ";
  for (std::size_t k = 0; k < p.series.size(); ++k)
    g += "$P" + std::to_string(k + 1) + " using 1:4 with points pt 7 ps 0.3 lc " + line_colour(k) + " notitle, ";
  g.resize(g.size() - 2);
  g += band;
  // Torque against time: the whole test in grey, the fitted points and the fit in colour.
  const std::string tl = p.time_known ? "time (s)" : "point number (no time channel)";
  // The legend names the grey points only when some were left out of the fit.
  bool unfitted = false;
  for (const auto& s : p.series) {
    std::size_t n = 0;
    for (const auto& b : s.branches) n += b.beta.size();
    unfitted |= s.all_time.size() > n;
  }
  g += Frame(0.65, 0.97, 0.45, 0.91, false, "", "torque (mN.m)") + (unfitted ? "set key bottom right opaque box\n" : "unset key\n") + "plot ";
  for (std::size_t k = 0; k < p.series.size(); ++k)
    g += std::string(k ? ", " : "") + "$W" + std::to_string(k + 1) + " using 1:2 with points pt 7 ps 0.25 lc rgb '#c8c8c8' " +
         (k == 0 && unfitted ? "title 'not fitted'" : "notitle");
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const std::string n = std::to_string(k + 1);
    g += ", $P" + n + " using 5:2 with points pt 7 ps 0.35 lc " + data_colour(k) + " notitle, $P" + n +
         " using 5:3 with lines lw 2 lc " + line_colour(k) + " notitle";
  }
  g += "\n";
  // Residuals against time.
  g += Frame(0.65, 0.97, 0.23, 0.43, true, tl, "residual (mN.m)") + "unset key\nplot ";
  for (std::size_t k = 0; k < p.series.size(); ++k)
    g += "$P" + std::to_string(k + 1) + " using 5:4 with points pt 7 ps 0.3 lc " + line_colour(k) + " notitle, ";
  g.resize(g.size() - 2);
  return g + band;
}

}  // namespace

std::string FitPlotScript(const FitPlot& p, const std::string& output) {
  const std::string ext = std::filesystem::path(output).extension().string();
  const bool png = ext == ".png" || ext == ".PNG";
  // gnuplot's SVG font sizes come out smaller than cairo's at the same number.
  const std::string small = png ? "10" : "12", large = png ? "14" : "16";
  std::string g = png ? "set terminal pngcairo size 1200,900 font 'sans,10'\n"
                      : "set terminal svg size 1200,900 dynamic font 'sans,12' background '#ffffff'\n";
  g += "set encoding utf8\nset termoption noenhanced\nset output " + Quote(output) + "\n";
  for (std::size_t k = 0; k < p.series.size(); ++k) DataBlocks(g, p.series[k], k);
  g += "set grid\nset multiplot title " + Quote(p.title) + " font '," + large + "' textcolor rgb '" + (p.ok ? "#1a7f37" : "#c0392b") +
       "'\n";
  for (std::size_t i = 0; i < p.caption.size(); ++i) {
    const bool warning = p.caption[i].find("warning(s)") != std::string::npos;
    g += "set label " + std::to_string(i + 1) + " " + Quote(p.caption[i]) + " at screen 0.03," +
         FormatDouble(0.145 - 0.027 * static_cast<double>(i)) + " left font '," + small + "'" +
         (warning ? " textcolor rgb '#c0392b'" : "") + "\n";
  }
  return g + Panels(p) + "unset multiplot\nunset output\n";
}

FitPlot MakeFitPlot(const analysis::TorsionFitResult& r, const std::vector<analysis::TorsionTest>& tests) {
  FitPlot p;
  p.ok = r.usable();
  p.title = "twistfit fit: " + r.model_name + " model (" + std::string(model::EvaluatorName(r.evaluator)) + " master curve), status " +
            analysis::ToString(r.status);
  p.sigma_mNm = r.core.sigma * 1e3;
  bool all_timed = true;
  for (const auto& t : tests) all_timed &= t.time_s.size() == t.torque_Nm.size() && !t.time_s.empty();
  p.time_known = all_timed;
  std::size_t offset = 0;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const auto& x = tests[t];
    PlotSeries s;
    s.label = Labels(tests, t);
    std::vector<double> when = x.time_s;
    if (!all_timed) {
      when.resize(x.torque_Nm.size());
      std::iota(when.begin(), when.end(), 1.0);
    }
    for (std::size_t i = 0; i < x.torque_Nm.size(); ++i)
      if (std::isfinite(when[i]) && std::isfinite(x.torque_Nm[i])) {
        s.all_time.push_back(when[i]);
        s.all_torque.push_back(x.torque_Nm[i] * 1e3);
      }
    const std::size_t count = t < r.points_per_test.size() ? r.points_per_test[t] : 0;
    if (offset + count <= r.fitted.size() && count > 0) {
      PlotBranch b;
      const std::size_t first = t < r.branches.size() ? r.branches[t].first : 0;
      b.time = FittedTimes(x, when, first, &r.fitted_beta[offset], &r.fitted_torque[offset], count);
      for (std::size_t k = offset; k < offset + count; ++k) {
        b.beta.push_back(r.fitted_beta[k]);
        b.torque.push_back(r.fitted_torque[k] * 1e3);
        b.fitted.push_back(r.fitted[k] * 1e3);
      }
      s.branches.push_back(std::move(b));
    }
    offset += count;
    p.series.push_back(std::move(s));
  }
  p.caption = Caption(r, p.series);
  return p;
}


void WriteFitPlot(const std::string& path, const analysis::TorsionFitResult& r,
                  const std::vector<analysis::TorsionTest>& tests) {
  namespace fs = std::filesystem;
  const std::string pid = std::to_string(::getpid());
  const std::string script = (fs::temp_directory_path() / ("twistfit_plot_" + pid + ".gp")).string();
  // The temporary output keeps the extension: the terminal is chosen by it.
  const fs::path target(path);
  const std::string tmp = (target.parent_path() / ("." + target.stem().string() + ".tmp" + pid + target.extension().string())).string();
  std::ofstream(script) << FitPlotScript(MakeFitPlot(r, tests), tmp);
  FILE* p = popen(("gnuplot '" + script + "' 2>&1").c_str(), "r");
  std::string msg;
  if (p) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) msg += buf;
  }
  const int rc = p ? pclose(p) : -1;
  std::error_code ec;
  fs::remove(script, ec);
  if (rc != 0 || !fs::exists(tmp)) {
    fs::remove(tmp, ec);
    const std::string first = msg.substr(0, msg.find('\n'));
    throw std::runtime_error("--plot " + path + ": gnuplot failed" + (first.empty() ? "" : ": " + first));
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("--plot " + path + ": cannot write: " + ec.message());
  }
}

}  // namespace twistfit::cli
