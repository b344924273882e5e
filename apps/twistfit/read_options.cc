#include "read_options.h"

#include <cstdio>

#include "twistfit/common/error.h"

namespace twistfit::cli {

void AddReadOptions(CLI::App* sub, io::ReadOptions* r, std::string* delimiter, std::string* decimal) {
  sub->add_option("--format", r->format, "Override format detection: " + std::string(io::FormatNames()));
  sub->add_option("--torque-column", r->torque_column, "Column to read as torque (name, or #K for field K)");
  sub->add_option("--angle-column", r->angle_column, "Column to read as twist angle");
  sub->add_option("--velocity-column", r->velocity_column, "Column to read as angular velocity");
  sub->add_option("--normal-force-column", r->normal_force_column, "Column to read as normal force");
  sub->add_option("--time-column", r->time_column, "Column to read as time");
  sub->add_option("--unit", r->column_units, "NAME=UNIT: the unit of a column (repeatable)");
  sub->add_option("--delimiter", *delimiter, "Plain CSV: field delimiter (, ; | or tab)");
  sub->add_option("--decimal", *decimal, "Decimal separator (. or ,)");
  sub->add_option("--skip", r->skip_lines, "Plain CSV: number of lines above the header row");
  sub->add_flag("--no-header", r->no_header, "Plain CSV: the first row is data");
  sub->add_flag("--skip-bad-rows", r->skip_bad_rows, "Skip rows with a wrong field count (warns) instead of failing");
}

void FinishReadOptions(io::ReadOptions* r, const std::string& delimiter, const std::string& decimal) {
  if (!delimiter.empty()) {
    if (delimiter == "tab" || delimiter == "TAB" || delimiter == "\\t" || delimiter == "\t") r->delimiter = '\t';
    else if (delimiter.size() == 1) r->delimiter = delimiter[0];
    else throw UsageError("--delimiter: expected one of , ; | tab, found \"" + delimiter + "\"");
  }
  if (!decimal.empty()) {
    if (decimal != "." && decimal != ",") throw UsageError("--decimal: expected . or ,, found \"" + decimal + "\"");
    r->decimal = decimal[0];
  }
  for (const auto& u : r->column_units)
    if (u.find('=') == std::string::npos || u.front() == '=')
      throw UsageError("--unit: expected NAME=UNIT, found \"" + u + "\"");
}

void PrintWarnings(const io::Dataset& ds) {
  for (const auto& w : ds.warnings) std::fprintf(stderr, "%s: warning: %s\n", ds.path.c_str(), w.c_str());
}

}  // namespace twistfit::cli
