// twistfit slip — the friction coefficient from the full-slip torque (../shared/docs/cli.md, "slip";
// the method: src/twistfit/analysis/slip.h).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "gnuplot.h"
#include "read_options.h"
#include "twistfit/analysis/hertz_option.h"
#include "twistfit/analysis/slip.h"
#include "twistfit/analysis/from_dataset.h"
#include "twistfit/common/error.h"
#include "twistfit/common/format.h"
#include "twistfit/io/reader.h"

namespace twistfit::cli {
namespace {

struct SlipCliOptions {
  std::vector<std::string> files;
  std::string step;
  QuantityOption P{"", Dimension::kForce, "P"};
  QuantityOption a{"", Dimension::kLength, "a"};
  QuantityOption a_sd{"", Dimension::kLength, "a-sd"};
  QuantityOption offset{"", Dimension::kTorque, "torque-offset"};
  std::string hertz, window = "auto", json, plot;
  double level = 0.95;
  io::ReadOptions read;
  std::string delimiter, decimal;
};

analysis::SlipOptions BuildOptions(const SlipCliOptions& c) {
  analysis::SlipOptions o;
  o.a = c.a.si_if_given();
  o.a_sd = c.a_sd.si_if_given();
  if (o.a_sd && !o.a) throw UsageError("--a-sd needs --a (the measured contact radius)");
  if (!c.hertz.empty()) o.hertz = analysis::SlipHertzOf(analysis::ParseHertzOption(c.hertz));
  o.torque_offset = c.offset.si_if_given();
  o.level = c.level;
  o.P_from_option = c.P.given();
  if (c.window != "auto") {
    const auto colon = c.window.find(':', 1);
    if (colon == std::string::npos) throw UsageError("--window: expected auto or LO:HI (twist, e.g. 0.1:0.3 or 5deg:15deg), found \"" + c.window + "\"");
    o.window_lo = ParseQuantity(c.window.substr(0, colon), Dimension::kAngle, "window");
    o.window_hi = ParseQuantity(c.window.substr(colon + 1), Dimension::kAngle, "window");
    if (!(*o.window_lo < *o.window_hi)) throw UsageError("--window: LO must be below HI, found \"" + c.window + "\"");
  }
  return o;
}

std::string SlipNum(double v) { return FormatSignificant(v, 5); }

std::string Line(const char* name, const analysis::SlipValue& v, const char* unit) {
  char buf[256];
  const std::string ci = v.has_interval ? "[" + SlipNum(v.lo) + ", " + SlipNum(v.hi) + "]" : "-";
  std::snprintf(buf, sizeof buf, "    %-16s %-12s %-28s %s\n", name, SlipNum(v.value).c_str(), ci.c_str(), unit);
  return buf;
}

std::string RepeatTable(const analysis::SlipRepeat& r, int level) {
  std::string out = "  " + r.source + ": " + r.status + "\n";
  char buf[512];
  std::snprintf(buf, sizeof buf, "    %-16s %-12s %-28s %s\n", "quantity", "value", (std::to_string(level) + "% interval").c_str(), "unit");
  out += buf;
  if (r.window && r.status == "ok") out += Line("mu", r.mu, "-");
  if (r.mu_static) out += Line("mu_static (peak)", *r.mu_static, "-");
  if (r.window) out += Line("torque_slip", r.torque_slip, "N.m");
  if (r.torque_peak) out += Line("torque_peak", *r.torque_peak, "N.m");
  out += Line("P", r.P, ("N, " + r.P_source).c_str());
  out += Line("a", r.a, ("m, " + r.a_source).c_str());
  out += Line("torque_offset", r.torque_offset, ("N.m, " + r.torque_offset_source).c_str());
  if (r.extrapolated) {
    out += Line("mu extrapolated", r.extrapolated->mu, "- (fit of the loading curve, not measured)");
  }
  if (r.window) {
    const auto& w = *r.window;
    std::snprintf(buf, sizeof buf,
                  "    window (%s): twist %s .. %s rad", w.automatic ? "auto" : "given", SlipNum(w.start_rad).c_str(), SlipNum(w.end_rad).c_str());
    out += buf;
    if (w.start_s) out += ", time " + SlipNum(*w.start_s) + " .. " + SlipNum(*w.end_s) + " s";
    out += ", " + std::to_string(w.points) + " points, x " + SlipNum(w.x_start) + " .. " + SlipNum(w.x_end) +
           " twist scales, plateau correction " + SlipNum(100 * w.correction) + " %\n";
    const auto& b = r.budget;
    std::snprintf(buf, sizeof buf,
                  "    uncertainty budget (share of var mu): torque %.2f, offset %.2f, correction %.2f, P %.2f, a %.2f; dominant: %s\n",
                  b.torque, b.torque_offset, b.plateau_correction, b.P, b.a, b.dominant.c_str());
    out += buf;
    out += "    serial correlation: lag-1 " + SlipNum(r.lag1_autocorrelation) + ", effective points " + SlipNum(r.effective_points) + "\n";
  }
  return out;
}

std::string Table(const analysis::SlipResult& r) {
  const int level = static_cast<int>(std::lround(r.level * 100));
  std::string out = "twistfit slip: " + std::to_string(r.repeats.size()) + " repeat(s), status " + r.status + "\n";
  for (const auto& rep : r.repeats) out += RepeatTable(rep, level);
  if (r.mean) {
    out += "  mean of " + std::to_string(r.mean->n) + " repeats:\n";
    out += Line("mu", r.mean->mu, ("- (sd between repeats " + SlipNum(r.mean->sd) + ")").c_str());
    if (r.mean->mu_static) out += Line("mu_static", *r.mean->mu_static, "-");
  }
  if (!r.warnings.empty()) {
    out += "  warnings:\n";
    for (const auto& w : r.warnings) out += "  - " + w + "\n";
  }
  return out;
}

// Torque (offset removed, mirrored to positive) against twist, the window marked, per repeat.
void WritePlot(const std::string& path, const analysis::SlipResult& r, const std::vector<analysis::TorsionTest>& tests) {
  std::string script, plot;
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  for (std::size_t k = 0; k < r.repeats.size() && k < tests.size(); ++k) {
    const auto& rep = r.repeats[k];
    const auto& t = tests[k];
    const std::string c = colours[k % 6], id = std::to_string(k);
    script += "$d" + id + " << EOD\n";
    for (std::size_t i = rep.branch_first; i <= rep.branch_last && i < t.beta_rad.size(); ++i)
      if (std::isfinite(t.beta_rad[i]) && std::isfinite(t.torque_Nm[i]))
        script += FormatDouble(rep.sign * t.beta_rad[i]) + " " +
                  FormatDouble(rep.sign * (t.torque_Nm[i] - rep.torque_offset.value) * 1e3) + "\n";
    script += "EOD\n";
    const std::string label = tests.size() > 1 ? " " + std::to_string(k + 1) : "";
    plot += std::string(plot.empty() ? "" : ", ") + "$d" + id + " using 1:2 with points pt 7 ps 0.35 lc rgb '" + c +
            "' title 'data" + label + "'";
    if (rep.window) {
      const auto& w = *rep.window;
      const double b0 = rep.sign * w.start_rad, b1 = rep.sign * w.end_rad, M = rep.torque_slip.value * 1e3;
      script += "$w" + id + " << EOD\n" + FormatDouble(b0) + " " + FormatDouble(M) + "\n" + FormatDouble(b1) + " " +
                FormatDouble(M) + "\nEOD\n";
      script += "set object " + std::to_string(k + 1) + " rect from " + FormatDouble(b0) + ", graph 0 to " +
                FormatDouble(b1) + ", graph 1 fc rgb '" + c + "' fs transparent solid 0.12 noborder behind\n";
      plot += ", $w" + id + " using 1:2 with lines lw 3 lc rgb 'black' title 'sliding torque" + label + " (window)'";
    }
    if (rep.torque_peak) {
      script += "$p" + id + " << EOD\n";
      std::size_t ip = rep.branch_first;  // the peak: the largest torque before the window
      const std::size_t stop = rep.window ? rep.window->first : rep.branch_last;
      for (std::size_t i = rep.branch_first; i <= stop; ++i)
        if (rep.sign * t.torque_Nm[i] > rep.sign * t.torque_Nm[ip]) ip = i;
      script += FormatDouble(rep.sign * t.beta_rad[ip]) + " " + FormatDouble(rep.torque_peak->value * 1e3) + "\nEOD\n";
      plot += ", $p" + id + " using 1:2 with points pt 9 ps 2 lc rgb 'black' title 'static peak" + label + "'";
    }
  }
  script += "set title 'twistfit slip: status " + r.status + " (shaded: full-slip window)'\n"
            "set xlabel 'twist angle (rad)'\nset ylabel 'torque - offset (mN.m)'\nset key bottom right\nset grid\n"
            "plot " + plot + "\n";
  WriteGnuplotSvg(path, script);
}

int RunSlip(const SlipCliOptions& c) {
  const analysis::SlipOptions o = BuildOptions(c);
  const std::vector<analysis::TorsionTest> tests = ReadTests(c.files, c.read, c.delimiter, c.decimal, c.step, c.P);
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "twistfit slip: %zu test(s)...\n", tests.size());
  const analysis::SlipResult r = analysis::SlipAnalysis(tests, o);
  auto j = analysis::ToJson(r, c.files);
  j["twistfit_version"] = TWISTFIT_VERSION;
  const std::string json = j.dump(2) + "\n", table = Table(r);
  WriteTableAndJson(table, json, c.json);
  if (!c.plot.empty()) WritePlot(c.plot, r, tests);
  return r.usable() ? 0 : 1;
}

}  // namespace

void SetupSlip(CLI::App* sub, int* exit_code) {
  auto opt = std::make_shared<SlipCliOptions>();
  sub->add_option("files", opt->files, "Rheometer exports (each test is a repeat; - for standard input)")->required();
  sub->add_option("--step", opt->step, "Step to use: number or exact name (default: every step with angle and torque)");
  sub->add_option("--P", opt->P.text, "Normal force, overriding the file's channel (e.g. 20N)");
  sub->add_option("--a", opt->a.text, "Measured contact radius (e.g. 5mm)");
  sub->add_option("--a-sd", opt->a_sd.text, "Standard uncertainty of --a");
  sub->add_option("--hertz", opt->hertz,
                  "a from Hertz: R=FRUIT_RADIUS,Estar=MODULUS[,plate][,R_sd=..][,Estar_sd=..] (R: each fruit's radius; plate: a fruit on a flat plate)");
  sub->add_option("--window", opt->window, "Full-slip window: auto, or LO:HI in twist (e.g. 0.15:0.3, 8deg:16deg)")->capture_default_str();
  sub->add_option("--torque-offset", opt->offset.text, "Torque zero offset (default: estimated from the unloaded or resting start)");
  sub->add_option("--level", opt->level, "Confidence level")->capture_default_str();
  sub->add_option("--json", opt->json, "Write the JSON report here ('-' = stdout)");
  sub->add_option("--plot", opt->plot, "Draw torque against twist with the window marked to this SVG (gnuplot)");
  AddReadOptions(sub, &opt->read, &opt->delimiter, &opt->decimal);
  sub->callback([opt, exit_code] { *exit_code = RunSlip(*opt); });
}

}  // namespace twistfit::cli
