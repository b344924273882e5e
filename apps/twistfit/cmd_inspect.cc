// twistfit inspect FILE [--json]: what the reader sees (../shared/docs/cli.md "inspect").
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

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
  std::vector<std::string> files;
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

// A unit as the tool prints it, the same way for every format: no vendor brackets ("[mN·m]"),
// "." between factors ("mN·m", "N m", "N*m" -> "mN.m", "N.m"), one micro sign (µ).
std::string DisplayUnit(std::string u) {
  while (u.size() >= 2 && ((u.front() == '[' && u.back() == ']') || (u.front() == '(' && u.back() == ')')))
    u = u.substr(1, u.size() - 2);
  auto replace = [&u](const std::string& from, const std::string& to) {
    for (std::size_t p = u.find(from); p != std::string::npos; p = u.find(from, p + to.size())) u.replace(p, from.size(), to);
  };
  replace("\u00b7", ".");  // middle dot
  replace("\u00d7", ".");  // multiplication sign
  replace("*", ".");
  replace(" ", ".");
  replace("\u03bc", "\u00b5");  // Greek mu -> micro sign
  return u;
}

// "lo .. hi UNIT" of a used column (SI, 6 digits), "-" when no value was read.
std::string RangeText(const io::Step& s, const io::ColumnInfo& c) {
  if (!c.used) return "";
  const io::ChannelRange& r = s.range[static_cast<int>(c.quantity)];
  if (std::isnan(r.min)) return "-";
  return FormatHuman(r.min) + " .. " + FormatHuman(r.max) + " " + c.si_unit;
}

std::string Table(const io::Dataset& ds) {
  std::string out;
  std::size_t with_torque = 0;
  for (const auto& s : ds.steps)
    for (const auto& c : s.columns) with_torque += c.used && c.quantity == io::Quantity::kTorque;
  out += ds.path + "\n";
  out += "  format " + ds.format + "   encoding " + ds.encoding + "   delimiter " + DelimiterName(ds.delimiter) +
         "   decimal " + ds.decimal + "\n";
  for (const auto& [k, v] : ds.metadata) out += "  " + Pad(k, 11) + v + "\n";
  out += "  " + std::to_string(ds.steps.size()) + " step(s), " + std::to_string(with_torque) +
         " with torque; * = column used for its quantity\n";
  for (const auto& s : ds.steps) {
    out += "\nstep " + std::to_string(s.index) + "  \"" + s.name + "\"  " + std::to_string(s.rows) + " rows  (line " +
           std::to_string(s.first_line) + ")" + (s.angular_velocity_derived ? "  angular velocity derived" : "") + "\n";
    const io::ChannelRange& t = s.range[static_cast<int>(io::Quantity::kTime)];
    if (!std::isnan(t.min)) out += "  duration " + FormatHuman(t.max - t.min) + " s\n";
    std::size_t wn = 6, wu = 4;
    for (const auto& c : s.columns) {
      wn = std::max(wn, Width(c.name) + 1);
      wu = std::max(wu, Width(DisplayUnit(c.unit)) + 1);
    }
    wn = std::min<std::size_t>(wn, 44);
    wu = std::min<std::size_t>(wu, 14);
    out += "  " + Pad(" field", 6) + Pad("column", wn) + Pad("unit", wu) + Pad("quantity", 17) + Pad("SI", 6) + Pad("scale", 8) + "range (SI)\n";
    for (const auto& c : s.columns) {
      std::string f = (c.used ? " * " : "   ") + std::to_string(c.field);
      std::string line = "  " + Pad(f, 6) + Pad(c.name, wn) + Pad(c.unit.empty() ? "-" : DisplayUnit(c.unit), wu) +
                         Pad(std::string(io::QuantityName(c.quantity)), 17) + Pad(c.si_unit.empty() ? "-" : c.si_unit, 6) +
                         Pad(c.quantity == io::Quantity::kOther ? "-" : FormatDouble(c.scale), 8) + RangeText(s, c);
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
    }
  }
  if (!ds.warnings.empty()) {
    out += "\nwarnings:\n";
    for (const auto& w : ds.warnings) out += "  " + w + "\n";
  }
  return out;
}

nlohmann::ordered_json Json(const io::Dataset& ds) {
  nlohmann::ordered_json j;
  j["path"] = ds.path;
  j["format"] = ds.format;
  j["encoding"] = ds.encoding;
  j["delimiter"] = ds.delimiter;
  j["decimal"] = ds.decimal;
  j["metadata"] = nlohmann::ordered_json::object();
  for (const auto& [k, v] : ds.metadata) j["metadata"][k] = v;
  j["steps"] = nlohmann::ordered_json::array();
  for (const auto& s : ds.steps) {
    nlohmann::ordered_json st;
    st["index"] = s.index;
    st["name"] = s.name;
    st["rows"] = s.rows;
    st["first_line"] = s.first_line;
    st["angular_velocity_derived"] = s.angular_velocity_derived;
    const io::ChannelRange& t = s.range[static_cast<int>(io::Quantity::kTime)];
    if (!std::isnan(t.min)) st["duration_s"] = t.max - t.min;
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
      cj["unit_display"] = DisplayUnit(c.unit);
      if (c.used && !std::isnan(s.range[static_cast<int>(c.quantity)].min))
        cj["range"] = {s.range[static_cast<int>(c.quantity)].min, s.range[static_cast<int>(c.quantity)].max};
      st["columns"].push_back(std::move(cj));
    }
    j["steps"].push_back(std::move(st));
  }
  j["warnings"] = ds.warnings;
  return j;
}

// Several files: each is reported in turn; one that cannot be read is reported and skipped, and
// the exit code is then 2 (the others are still shown).
int RunInspect(InspectOptions& o) {
  FinishReadOptions(&o.read, o.delimiter, o.decimal);
  o.read.metadata_only = true;
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  std::string tables;
  int rc = 0;
  for (const auto& file : o.files) {
    try {
      const io::Dataset ds = io::ReadFile(file, o.read);
      if (o.json) {
        PrintWarnings(ds);
        all.push_back(Json(ds));
      } else {
        tables += (tables.empty() ? "" : "\n") + Table(ds);
      }
    } catch (const std::exception& e) {
      if (o.files.size() == 1) throw;
      std::fprintf(stderr, "twistfit: error: %s\n", e.what());
      rc = 2;
    }
  }
  if (o.json) {
    const auto& out = o.files.size() == 1 ? all.at(0) : all;  // one file: the object of ../shared/docs/cli.md
    if (!all.empty()) WriteOutput("-", out.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
  } else {
    WriteOutput("-", tables);
  }
  return rc;
}

}  // namespace

void SetupInspect(CLI::App* sub, int* exit_code) {
  auto o = std::make_shared<InspectOptions>();
  sub->add_option("FILE", o->files, "Rheometer exports (one or more; - for standard input)")->required();
  sub->add_flag("--json", o->json, "Machine-readable JSON on stdout (an array for several files)");
  AddReadOptions(sub, &o->read, &o->delimiter, &o->decimal);
  sub->callback([o, exit_code] { *exit_code = RunInspect(*o); });
}

}  // namespace twistfit::cli
