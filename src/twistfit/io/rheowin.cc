// Thermo HAAKE RheoWin ASCII export: ';' with leading and trailing delimiters, "name in unit" or
// "name / unit" headers, "segment|point" ids, a single space for a missing value (../shared/docs/formats.md 4).
#include <string>
#include <vector>

#include "twistfit/io/internal.h"

namespace twistfit::io {
namespace {

// Splits on the first " in " or " / " (the unit "1/s" itself contains '/').
void SplitNameUnit(std::string_view cell, std::string* name, std::string* unit) {
  const std::string_view t = TrimView(cell);
  const std::size_t a = t.find(" in "), b = t.find(" / ");
  const std::size_t p = std::min(a, b);
  if (p == std::string_view::npos) {
    *name = std::string(t);
    unit->clear();
    return;
  }
  *name = std::string(TrimView(t.substr(0, p)));
  *unit = std::string(TrimView(t.substr(p + (p == a ? 4 : 3))));
}

bool SegmentOf(std::string_view id, std::string* seg) {
  const std::size_t bar = id.find('|');
  if (bar == std::string_view::npos || bar == 0) return false;
  for (std::size_t i = 0; i < id.size(); ++i)
    if (i != bar && (id[i] < '0' || id[i] > '9')) return false;
  *seg = std::string(id.substr(0, bar));
  return bar + 1 < id.size();
}

// The four lines above the table: the .rwd path, "Company / Operator: ...", "Date / Time /
// Version: 11.10.2017 / 13:47:12 / HAAKE RheoWin 4.63.0003", "Substance / Sample no: ... / ...".
void HeaderLine(ReadContext& ctx, std::string_view line, std::uint64_t number) {
  const std::string_view t = TrimView(line);
  const std::size_t colon = t.find(": ");
  if (colon == std::string_view::npos) {
    if (number == 1 && !t.empty()) AddMetadata(ctx, "filename", t);
    return;
  }
  const std::string_view key = t.substr(0, colon), value = t.substr(colon + 2);
  if (TrimView(key) == "Date / Time / Version") {
    const std::size_t a = value.find(" / "), b = a == std::string_view::npos ? a : value.find(" / ", a + 3);
    if (b != std::string_view::npos) {
      AddMetadata(ctx, "run date", std::string(value.substr(0, a)) + " " + std::string(value.substr(a + 3, b - a - 3)));
      ctx.ds.metadata.emplace_back("software", std::string(TrimView(value.substr(b + 3))));
      return;
    }
  }
  AddMetadata(ctx, key, value);
}

}  // namespace

void ReadRheoWin(ReadContext& ctx) {
  ctx.delimiter = ';';
  bool mixed = false;
  const char d = SniffDecimal(SampleRows(ctx, ';', 400), &mixed, nullptr, nullptr);
  ctx.decimal = ctx.opt.decimal ? ctx.opt.decimal : (d ? d : ',');
  RowReader rows(ctx.src, ';', false);
  std::vector<std::string> names, units;
  std::uint64_t header_line = 0;
  while (rows.Next()) {
    if (rows.size() >= 2 && TrimView(rows.field(0)).empty() && !rows.blank()) {
      header_line = rows.line_number();
      break;
    }
    HeaderLine(ctx, rows.line(), rows.line_number());
  }
  if (!header_line) ctx.Fail(rows.line_number(), 0, "expected a RheoWin header row starting with ';', found none");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::string n, u;
    SplitNameUnit(rows.field(i), &n, &u);
    names.push_back(n);
    units.push_back(u);
  }
  names[0] = "segment|point";
  if (names.size() > 1 && names.back().empty()) {  // the trailing ';' ("lixo")
    names.pop_back();
    units.pop_back();
  }
  std::optional<StepBuilder> b;
  std::string current;
  int index = 0;
  while (rows.Next()) {
    if (rows.blank()) continue;
    std::string seg;
    const std::string_view id = TrimView(rows.field(0));
    if (!SegmentOf(id, &seg))
      ctx.Fail(rows.line_number(), 1, "expected a \"segment|point\" id such as \"3|7\", found \"" + std::string(id) + "\"");
    if (!b || seg != current) {
      if (b) ctx.ds.steps.push_back(b->Finish());
      current = seg;
      b.emplace(ctx, ++index, "segment " + seg, rows.line_number());
      b->SetColumns(names, units, header_line, true, {0});
    }
    b->AddRow(rows.fields(), rows.line_number(), true);
  }
  if (b) ctx.ds.steps.push_back(b->Finish());
  if (!index) ctx.Fail(header_line + 1, 0, "expected data rows after the RheoWin header, found the end of the file");
}

}  // namespace twistfit::io
