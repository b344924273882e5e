// apps/twistfit/gnuplot.h — render a gnuplot script to an SVG file, atomically.
#pragma once

#include <string>

namespace twistfit::cli {

// Runs gnuplot on `script` (plot commands; data inline as datablocks, `$name << EOD`) with the
// SVG terminal (width x height pixels) and writes the figure to svg_path through a temporary
// file and a rename. Throws std::runtime_error naming the path when gnuplot is missing or fails.
void WriteGnuplotSvg(const std::string& svg_path, const std::string& script, int width = 900, int height = 650);

}  // namespace twistfit::cli
