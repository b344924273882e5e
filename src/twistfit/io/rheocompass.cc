// Anton Paar RheoCompass text exports: standard ("Interval data:"), compact ("Interval:"), the
// Excel re-save (quoted, TAB-padded, cp1252), English/French/German keywords (../shared/docs/formats.md 2a-2d).
#include <cstdlib>
#include <string>
#include <vector>

#include "twistfit/io/internal.h"

namespace twistfit::io {
namespace {

enum class Key { kNone, kProject, kTest, kResult, kIntervalPoints, kIntervalData, kIntervalCompact };

Key Keyword(std::string_view f0) {
  const std::string_view t = TrimView(f0);
  for (std::string_view k : {"Project:", "Projet:", "Projekt:"}) if (t == k) return Key::kProject;
  if (t == "Test:") return Key::kTest;
  for (std::string_view k : {"Result:", "Résultat:", "Ergebnis:"}) if (t == k) return Key::kResult;
  for (std::string_view k : {"Interval and data points:", "Intervalle et points de données:", "Intervall und Datenpunkte:"})
    if (t == k) return Key::kIntervalPoints;
  for (std::string_view k : {"Interval data:", "Interval données:", "Intervalldaten:", "Intervalle données:"})
    if (t == k) return Key::kIntervalData;
  for (std::string_view k : {"Interval:", "Intervalle:", "Intervall:"}) if (t == k) return Key::kIntervalCompact;
  return Key::kNone;
}

bool IsPointNoName(std::string_view n) {
  const std::string s = NormalizeName(n);
  return s == "point no." || s == "meas. pts." || s == "messpunkt" || s == "point n°" || s == "n° de point";
}

bool IsInvalidLabel(std::string_view cell) {
  return cell.find("(invalid") != std::string_view::npos || cell.find("(ungültig") != std::string_view::npos;
}

}  // namespace

void ReadRheoCompass(ReadContext& ctx) {
  // Delimiter: TAB unless the keyword lines use ',' or ';' (../shared/docs/formats.md 2d).
  const auto sample = SampleRows(ctx, '\t', 400);
  ctx.delimiter = '\t';
  for (const auto& r : sample) {
    if (r.size() == 1 && Keyword(r[0]) == Key::kNone) {
      for (char d : {';', ','}) {
        const std::size_t p = r[0].find(d);
        if (p != std::string::npos && Keyword(r[0].substr(0, p)) != Key::kNone) { ctx.delimiter = d; break; }
      }
      if (ctx.delimiter != '\t') break;
    }
  }
  if (ctx.opt.decimal) {
    ctx.decimal = ctx.opt.decimal;
  } else {
    bool mixed = false;
    const auto rows = ctx.delimiter == '\t' ? sample : SampleRows(ctx, ctx.delimiter, 400);
    const char d = SniffDecimal(rows, &mixed, nullptr, nullptr);
    ctx.decimal = d ? d : '.';
    if (ctx.delimiter == ',') ctx.decimal = '.';
  }
  RowReader rows(ctx.src, ctx.delimiter, true);
  std::string test, result, interval;
  long declared = -1;
  int index = 0;
  bool pending = rows.Next();
  while (pending) {
    const Key key = Keyword(rows.field(0));
    pending = false;
    if (key == Key::kProject) AddMetadata(ctx, "project", rows.field(1));
    if (key == Key::kTest) {
      AddMetadata(ctx, "test", rows.field(1));
      test = std::string(TrimView(rows.field(1)));
      result.clear();
    } else if (key == Key::kResult) {
      result = std::string(TrimView(rows.field(1)));
    } else if (key == Key::kIntervalPoints) {
      interval = std::string(TrimView(rows.field(1)));
      declared = std::atol(std::string(TrimView(rows.field(2))).c_str());
    } else if (key == Key::kIntervalData || key == Key::kIntervalCompact) {
      std::vector<std::string> names;
      std::uint64_t names_line = rows.line_number();
      if (key == Key::kIntervalCompact) {
        interval = std::string(TrimView(rows.field(1)));
        declared = -1;
        if (!rows.Next()) ctx.Fail(names_line + 1, 0, "expected a row of column names after \"Interval:\", found the end of the file");
        names_line = rows.line_number();
        names = TrimmedCopies(rows.fields());
      } else {
        names = TrimmedCopies(rows.fields());
        names[0].clear();  // the keyword cell: data rows leave this column empty
      }
      while (!names.empty() && names.back().empty()) names.pop_back();  // TAB padding
      // Qualifier row, then units row.
      if (!rows.Next()) ctx.Fail(names_line + 1, 0, "expected a qualifier row under the column names, found the end of the file");
      if (!rows.Next()) ctx.Fail(names_line + 2, 0, "expected a row of units under the column names, found the end of the file");
      const std::uint64_t units_line = rows.line_number();
      std::vector<std::string> units = TrimmedCopies(rows.fields());
      int point_field = -1;
      for (std::size_t i = 0; i < names.size(); ++i)
        if (IsPointNoName(names[i])) { point_field = static_cast<int>(i); break; }
      ++index;
      std::string name = test;
      if (!result.empty()) name += (name.empty() ? "" : " / ") + result;
      name += (name.empty() ? "interval " : " / interval ") + (interval.empty() ? std::string("1") : interval);
      StepBuilder b(ctx, index, name, names_line);
      b.set_allow_short(true);
      std::vector<int> skip;
      if (point_field >= 0) skip.push_back(point_field);
      b.SetColumns(names, units, units_line, false, skip);
      std::size_t points = 0, invalid = 0, continuation = 0;
      while (rows.Next()) {
        if (rows.blank()) break;
        if (Keyword(rows.field(0)) != Key::kNone) { pending = true; break; }
        if (point_field >= 0) {
          const std::string_view p = TrimView(rows.field(static_cast<std::size_t>(point_field)));
          if (p.empty()) { ++continuation; continue; }  // raw-waveform continuation row
          ++points;
          if (IsInvalidLabel(p)) { ++invalid; continue; }
        } else {
          ++points;
        }
        b.AddRow(rows.fields(), rows.line_number(), true);
      }
      const std::string tag = "step " + std::to_string(index) + " (" + name + "): ";
      if (invalid) ctx.Warn(tag + std::to_string(invalid) + " point(s) marked invalid by the instrument, skipped");
      if (continuation)
        ctx.Warn(tag + std::to_string(continuation) + " raw-waveform continuation row(s) (empty \"Point No.\") not read as points");
      if (declared >= 0 && static_cast<std::size_t>(declared) != points)
        ctx.Warn(tag + "the header declares " + std::to_string(declared) + " points, found " + std::to_string(points));
      ctx.ds.steps.push_back(b.Finish());
      declared = -1;
      if (pending) continue;
    }
    pending = rows.Next();
  }
}

}  // namespace twistfit::io
