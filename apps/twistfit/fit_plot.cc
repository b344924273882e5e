// The `fit --plot` figure: data, fitted curve and residuals, drawn by gnuplot (fit_plot.h).
#include "fit_plot.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "twistfit/common/format.h"

namespace twistfit::cli {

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
