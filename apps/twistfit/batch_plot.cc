// One plot per batch group (gnuplot SVG, as `fit --plot`): the fitted curves over the data, and
// mu across the group's samples.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <fstream>
#include <stdexcept>

#include "batch_report.h"
#include "twistfit/batch/summary.h"
#include "twistfit/common/format.h"

namespace twistfit::cli {
namespace {

constexpr std::size_t kMaxCurves = 60;
constexpr std::size_t kMaxNamedSamples = 25;  // up to this many, the mu panel names each sample

// Inside a double-quoted gnuplot string (where a backslash-n is a line break).
std::string DoubleQuoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) out += c == '"' || c == '\\' ? std::string("\\") + c : c == '\n' ? std::string("\\n") : std::string(1, c);
  return out + "\"";
}

std::string G4(double v) { return FormatSignificant(v, 4); }

// A sample name as a gnuplot data-file string (double quotes; a quote inside becomes ').
std::string DataString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? '\'' : c;
  return out + "\"";
}

// "mu 0.27 [0.26, 0.28] (95% interval of the mean), sd 0.012, tau 0.009 (between fruit)"
std::string MuLine(const batch::GroupStatistics& mu) {
  if (!mu.mean) return "no mu";
  // enough digits for the interval's half-width to show two of its own (a tight group: 0.27002 [0.27001, 0.27004])
  int digits = 4;
  if (mu.ci_lo && *mu.ci_hi > *mu.ci_lo && *mu.mean != 0)
    digits = std::clamp(int(std::ceil(std::log10(std::abs(*mu.mean) / (0.5 * (*mu.ci_hi - *mu.ci_lo))))) + 2, 4, 12);
  std::string s = "mean mu " + FormatSignificant(*mu.mean, digits);
  if (mu.ci_lo) s += " [" + FormatSignificant(*mu.ci_lo, digits) + ", " + FormatSignificant(*mu.ci_hi, digits) + "] (95% interval of the mean)";
  if (mu.sd) s += ", sd " + G4(*mu.sd);
  if (mu.tau) s += ", tau " + G4(*mu.tau) + " (between-fruit sd)";
  return s;
}

std::string Escape(const std::string& s) {  // inside a single-quoted gnuplot string
  std::string out;
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out;
}

// Runs gnuplot on `script`; throws with its output when it fails.
void RunGnuplot(const std::string& script) {
  const std::string cmd = "gnuplot '" + script + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string msg;
  if (p) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) msg += buf;
  }
  if (!p || pclose(p) != 0) throw std::runtime_error("gnuplot failed (is gnuplot installed?): " + msg);
}

}  // namespace

void WriteGroupPlot(batch::Store& store, const std::string& group, const batch::GroupStatistics& mu,
                    const std::string& svg_path) {
  namespace fs = std::filesystem;
  const std::string base = svg_path + ".tmp." + std::to_string(::getpid());
  const std::string curves = base + ".curves", mus = base + ".mu", script = base + ".gp", tmp_svg = base;
  std::size_t total = 0, drawn = 0, with_mu = 0;
  store.ForEachCurve(group, [&](const std::string&, const batch::Curve&) { ++total; });
  {
    std::ofstream d(curves);
    const std::size_t step = total > kMaxCurves ? (total + kMaxCurves - 1) / kMaxCurves : 1;
    std::size_t i = 0;
    store.ForEachCurve(group, [&](const std::string&, const batch::Curve& c) {
      if (i++ % step != 0) return;
      ++drawn;
      for (std::size_t k = 0; k < c.beta_rad.size(); ++k)
        d << FormatDouble(c.beta_rad[k]) << ' ' << FormatDouble(c.torque_Nm[k] * 1e3) << ' '
          << FormatDouble(c.fitted_Nm[k] * 1e3) << '\n';
      d << "\n\n";
    });
    std::ofstream m(mus);
    store.ForEachSample([&](const batch::SampleRow& row) {
      if (row.group != group || !row.has_result) return;
      const batch::SampleResult r = batch::ParseSummaryText(row.summary);
      const batch::Estimate& e = r.estimates[0];
      if (r.status != batch::kStatusOk || !e.value) return;
      ++with_mu;
      m << with_mu << ' ' << FormatDouble(*e.value) << ' ' << FormatDouble(e.lo.value_or(*e.value)) << ' '
        << FormatDouble(e.hi.value_or(*e.value)) << ' ' << DataString(row.sample) << '\n';
    });
  }
  // slip keeps the data with the sliding torque over its window as the "fitted" curve
  const std::optional<batch::RunInfo> info = store.Info();
  const bool slip = info && info->command == "slip";
  const std::string title = "group " + (group.empty() ? std::string("(none)") : group) + " (batch --command " +
                            (info ? info->command : std::string("fit")) + "): " + std::to_string(total) + " ok samples" +
                            (drawn < total ? " (" + std::to_string(drawn) + " curves drawn)" : std::string()) + "\n" +
                            MuLine(mu);
  {
    std::ofstream g(script);
    g << "set terminal svg size 900,800 font 'sans,12'\nset output '" << Escape(tmp_svg) << "'\n"
      << "set termoption noenhanced\n"  // sample names as written: no sub/superscripts from '_' or '^'
      << "set multiplot layout 2,1 title " << DoubleQuoted(title) << "\n"
      << "set grid\nset key bottom right\nset xlabel 'twist angle (rad)'\nset ylabel '"
      << (slip ? "torque - offset (mN.m)" : "torque (mN.m)") << "'\n";
    if (drawn > 0)
      g << "plot '" << Escape(curves) << "' using 1:2 with points pt 7 ps 0.25 lc rgb '#999999' title 'data', '' using 1:3 "
        << "with lines lw " << (slip ? "2" : "1") << " lc rgb '#d62728' title '"
        << (slip ? "sliding torque over the full-slip window" : "fits") << "'\n";
    else
      g << "set label 1 'no ok sample' at graph 0.5,0.5 center\nplot [0:1][0:1] NaN notitle\nunset label 1\n";
    g << "set xlabel 'sample (manifest order)'\nset ylabel 'mu" << (slip ? " (kinetic)" : "") << "'\nset key below horizontal\n";
    if (with_mu > 0) {
      g << "set xrange [0.5:" << with_mu << ".5]\n";
      if (with_mu <= kMaxNamedSamples) g << "set xtics rotate by -30 left\nset xlabel ''\n";
      else g << "set xtics format '%.0f'\n";
      std::string extra;
      if (mu.pi_lo)
        g << "set object 1 rect from graph 0, first " << FormatDouble(*mu.pi_lo) << " to graph 1, first "
          << FormatDouble(*mu.pi_hi) << " fc rgb '#1f77b4' fs transparent solid 0.12 noborder\n";
      if (mu.re_mean) extra = ", " + FormatDouble(*mu.re_mean) + " with lines lc rgb '#1f77b4' lw 2 title 'random-effects mean" +
                              (mu.pi_lo ? std::string(" (band: 95% prediction for a new fruit)") : std::string()) + "'";
      else if (mu.mean) extra = ", " + FormatDouble(*mu.mean) + " with lines lc rgb '#1f77b4' lw 2 title 'mean'";
      g << "plot '" << Escape(mus) << "' using 1:2:3:4" << (with_mu <= kMaxNamedSamples ? ":xticlabels(5)" : "")
        << " with yerrorbars pt 7 ps 0.5 lc rgb 'black' title 'mu per sample, 95% interval'" << extra << "\n";
    } else {
      g << "set label 1 'no mu' at graph 0.5,0.5 center\nplot [0:1][0:1] NaN notitle\n";
    }
    g << "unset multiplot\n";
  }
  std::error_code ec;
  try {
    RunGnuplot(script);
  } catch (...) {
    for (const auto& f : {curves, mus, script, tmp_svg}) fs::remove(f, ec);
    throw;
  }
  for (const auto& f : {curves, mus, script}) fs::remove(f, ec);
  fs::rename(tmp_svg, svg_path, ec);
  if (ec) {
    fs::remove(tmp_svg, ec);
    throw std::runtime_error(svg_path + ": cannot write: " + ec.message());
  }
}

}  // namespace twistfit::cli
