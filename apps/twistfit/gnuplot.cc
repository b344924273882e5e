#include "gnuplot.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>


namespace twistfit::cli {

void WriteGnuplotSvg(const std::string& svg_path, const std::string& script, int width, int height) {
  namespace fs = std::filesystem;
  const std::string tag = std::to_string(::getpid());
  const std::string tmp_svg = svg_path + ".tmp." + tag;
  const std::string err = (fs::temp_directory_path() / ("twistfit_gnuplot_" + tag + ".err")).string();
  const std::string cmd = "gnuplot 2>'" + err + "'";
  FILE* p = popen(cmd.c_str(), "w");
  int rc = -1;
  if (p) {
    const std::string full = "set terminal svg size " + std::to_string(width) + "," + std::to_string(height) +
                             " dynamic font 'sans,12'\nset output '" + tmp_svg + "'\n" + script + "\nunset output\n";
    std::fwrite(full.data(), 1, full.size(), p);
    rc = pclose(p);
  }
  std::string msg;
  if (FILE* e = std::fopen(err.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, e)) msg += buf;
    std::fclose(e);
  }
  std::error_code ec;
  fs::remove(err, ec);
  if (rc != 0 || !fs::exists(tmp_svg)) {
    fs::remove(tmp_svg, ec);
    throw std::runtime_error("--plot " + svg_path + ": gnuplot failed (is gnuplot installed?): " + msg);
  }
  fs::rename(tmp_svg, svg_path, ec);
  if (ec) {
    fs::remove(tmp_svg, ec);
    throw std::runtime_error("--plot " + svg_path + ": cannot write: " + ec.message());
  }
}

}  // namespace twistfit::cli
