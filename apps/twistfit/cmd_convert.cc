// twistfit convert FILE [--step N|NAME] [-o OUT.csv]: a tidy SI table (docs/cli.md "convert").
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "read_options.h"
#include "twistfit/common/error.h"
#include "twistfit/common/format.h"
#include "twistfit/io/reader.h"

namespace twistfit::cli {

namespace {

struct ConvertOptions {
  std::string file;
  std::string out = "-";
  io::ReadOptions read;
  std::string delimiter, decimal;
};

void Cell(std::string& out, const std::vector<double>& v, std::size_t i) {
  out += ',';
  if (i < v.size() && !std::isnan(v[i])) out += FormatDouble(v[i]);
}


int RunConvert(ConvertOptions& o) {
  CheckOutputPaths({{"-o", o.out}});
  FinishReadOptions(&o.read, o.delimiter, o.decimal);
  const io::Dataset ds = io::ReadFile(o.file, o.read);
  PrintWarnings(ds);
  std::string csv = "step,time_s,angle_rad,angular_velocity_rad_s,torque_Nm,normal_force_N\n";
  std::size_t written = 0;
  for (const auto& s : ds.steps) {
    if (!s.has_data) continue;
    bool torque = false;
    for (const auto& c : s.columns) torque = torque || (c.used && c.quantity == io::Quantity::kTorque);
    if (o.read.step.empty() && !torque) continue;
    const std::string idx = std::to_string(s.index);
    for (std::size_t i = 0; i < s.rows; ++i) {
      csv += idx;
      Cell(csv, s.time_s, i);
      Cell(csv, s.angle_rad, i);
      Cell(csv, s.angular_velocity_rad_s, i);
      Cell(csv, s.torque_Nm, i);
      Cell(csv, s.normal_force_N, i);
      csv += '\n';
    }
    std::fprintf(stderr, "%s: step %d \"%s\": %zu rows%s\n", ds.path.c_str(), s.index, s.name.c_str(), s.rows,
                 s.angular_velocity_derived ? " (angular velocity derived from angle and time)" : "");
    ++written;
  }
  if (!written)
    throw InputError({ds.path, 0, 0}, "expected at least one step with a torque column, found none (" +
                                          std::to_string(ds.steps.size()) +
                                          " step(s); see `twistfit inspect`, or use --step or --torque-column)");
  WriteOutput(o.out, csv);
  return 0;
}

}  // namespace

void SetupConvert(CLI::App* sub, int* exit_code) {
  auto o = std::make_shared<ConvertOptions>();
  sub->add_option("FILE", o->file, "Rheometer export")->required();
  sub->add_option("--step", o->read.step, "Step number (1-based, file order) or exact name; default: every step with torque");
  sub->add_option("-o,--output", o->out, "Output CSV (default: stdout); written atomically");
  AddReadOptions(sub, &o->read, &o->delimiter, &o->decimal);
  sub->callback([o, exit_code] { *exit_code = RunConvert(*o); });
}

}  // namespace twistfit::cli
