// twistfit inspect FILE [--json]: what the reader sees (docs/cli.md "inspect").
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "read_options.h"
#include "twistfit/common/error.h"
#include "twistfit/common/format.h"
#include "twistfit/io/reader.h"

namespace twistfit::cli {

namespace {

struct InspectOptions {
  std::string file;
  bool json = false;
  io::ReadOptions read;
  std::string delimiter, decimal;
};

std::string DelimiterName(const std::string& d) { return d == "\t" ? "TAB" : d; }

// Display width in UTF-8 code points.
std::size_t Width(const std::string& s) {
  std::size_t cps = 0;
  for (unsigned char c : s) cps += (c & 0xC0) != 0x80;
  return cps;
}

std::string Pad(const std::string& s, std::size_t width) {
  const std::size_t w = Width(s);
  return w >= width ? s + " " : s + std::string(width - w, ' ');
}

std::string Table(const io::Dataset& ds) {
  std::string out;
  std::size_t with_torque = 0;
  for (const auto& s : ds.steps)
    for (const auto& c : s.columns) with_torque += c.used && c.quantity == io::Quantity::kTorque;
  out += ds.path + "\n";
  out += "  format " + ds.format + "   encoding " + ds.encoding + "   delimiter " + DelimiterName(ds.delimiter) +
         "   decimal " + ds.decimal + "\n";
  out += "  " + std::to_string(ds.steps.size()) + " step(s), " + std::to_string(with_torque) +
         " with torque; * = column used for its quantity\n";
  for (const auto& s : ds.steps) {
    out += "\nstep " + std::to_string(s.index) + "  \"" + s.name + "\"  " + std::to_string(s.rows) + " rows  (line " +
           std::to_string(s.first_line) + ")" + (s.angular_velocity_derived ? "  angular velocity derived" : "") + "\n";
    std::size_t wn = 6, wu = 4;
    for (const auto& c : s.columns) {
      wn = std::max(wn, Width(c.name) + 1);
      wu = std::max(wu, Width(c.unit) + 1);
    }
    wn = std::min<std::size_t>(wn, 44);
    wu = std::min<std::size_t>(wu, 14);
    out += "  " + Pad(" field", 6) + Pad("column", wn) + Pad("unit", wu) + Pad("quantity", 17) + Pad("SI", 6) + "scale\n";
    for (const auto& c : s.columns) {
      std::string f = (c.used ? " * " : "   ") + std::to_string(c.field);
      out += "  " + Pad(f, 6) + Pad(c.name, wn) + Pad(c.unit.empty() ? "-" : c.unit, wu) +
             Pad(std::string(io::QuantityName(c.quantity)), 17) + Pad(c.si_unit.empty() ? "-" : c.si_unit, 6) +
             (c.quantity == io::Quantity::kOther ? "-" : FormatDouble(c.scale)) + "\n";
    }
  }
  if (!ds.warnings.empty()) {
    out += "\nwarnings:\n";
    for (const auto& w : ds.warnings) out += "  " + w + "\n";
  }
  return out;
}

std::string Json(const io::Dataset& ds) {
  nlohmann::ordered_json j;
  j["path"] = ds.path;
  j["format"] = ds.format;
  j["encoding"] = ds.encoding;
  j["delimiter"] = ds.delimiter;
  j["decimal"] = ds.decimal;
  j["steps"] = nlohmann::ordered_json::array();
  for (const auto& s : ds.steps) {
    nlohmann::ordered_json st;
    st["index"] = s.index;
    st["name"] = s.name;
    st["rows"] = s.rows;
    st["first_line"] = s.first_line;
    st["angular_velocity_derived"] = s.angular_velocity_derived;
    st["columns"] = nlohmann::ordered_json::array();
    for (const auto& c : s.columns) {
      nlohmann::ordered_json cj;
      cj["name"] = c.name;
      cj["unit"] = c.unit;
      cj["quantity"] = std::string(io::QuantityName(c.quantity));
      cj["si_unit"] = c.si_unit;
      cj["scale"] = c.scale;
      cj["used"] = c.used;
      cj["field"] = c.field;
      st["columns"].push_back(std::move(cj));
    }
    j["steps"].push_back(std::move(st));
  }
  j["warnings"] = ds.warnings;
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

int RunInspect(InspectOptions& o) {
  FinishReadOptions(&o.read, o.delimiter, o.decimal);
  o.read.metadata_only = true;
  const io::Dataset ds = io::ReadFile(o.file, o.read);
  if (o.json) {
    PrintWarnings(ds);
    WriteOutput("-", Json(ds));
  } else {
    WriteOutput("-", Table(ds));
  }
  return 0;
}

}  // namespace

void SetupInspect(CLI::App* sub, int* exit_code) {
  auto o = std::make_shared<InspectOptions>();
  sub->add_option("FILE", o->file, "Rheometer export")->required();
  sub->add_flag("--json", o->json, "Machine-readable JSON on stdout");
  AddReadOptions(sub, &o->read, &o->delimiter, &o->decimal);
  sub->callback([o, exit_code] { *exit_code = RunInspect(*o); });
}

}  // namespace twistfit::cli
