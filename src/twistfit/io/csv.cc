// Plain CSV/TSV (bad-input.md): delimiter and decimal sniffed, preamble skipped, header row with
// units in the names or in a units row; the tool's own `convert` output reads back unchanged.
#include <algorithm>
#include <string>
#include <vector>

#include "twistfit/common/error.h"
#include "twistfit/io/internal.h"
#include "twistfit/io/number.h"

namespace twistfit::io {
namespace {

constexpr std::string_view kOwnHeader[] = {"step", "time_s", "angle_rad", "angular_velocity_rad_s", "torque_Nm",
                                           "normal_force_N"};
constexpr std::string_view kOwnUnits[] = {"", "s", "rad", "rad/s", "N.m", "N"};

bool Blank(const std::vector<std::string>& r) {
  for (const auto& c : r)
    if (!TrimView(c).empty()) return false;
  return true;
}

bool IsComment(const std::vector<std::string>& r) { return !r.empty() && !r[0].empty() && r[0][0] == '#'; }

struct Block {
  std::size_t start = 0;  // index into the sample rows
  std::size_t length = 0; // rows in the block (blank rows inside do not count or break)
  std::size_t width = 0;
};

// The longest run of consecutive non-blank rows with one field count (>= 2).
Block LongestBlock(const std::vector<std::vector<std::string>>& rows) {
  Block best, cur;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (Blank(rows[i]) || IsComment(rows[i])) continue;
    const std::size_t w = rows[i].size();
    if (w == cur.width && cur.length > 0) {
      ++cur.length;
    } else {
      cur = Block{i, 1, w};
    }
    if (w >= 2 && cur.length > best.length) best = cur;  // ties: the earlier block
  }
  return best;
}

std::string Shown(char d) { return d == '\t' ? "TAB" : std::string("'") + d + "'"; }

}  // namespace

void ReadCsv(ReadContext& ctx) {
  // 1. Delimiter: the candidate whose longest consistent block is longest (then widest).
  std::vector<std::vector<std::string>> sample;
  Block block;
  if (ctx.opt.delimiter) {
    ctx.delimiter = ctx.opt.delimiter;
    sample = SampleRows(ctx, ctx.delimiter, 2000);
    block = LongestBlock(sample);
  } else {
    char best = 0;
    for (char d : {'\t', ';', ',', '|'}) {
      auto s = SampleRows(ctx, d, 2000);
      const Block b = LongestBlock(s);
      if (b.width >= 2 && (b.length > block.length || (b.length == block.length && b.width > block.width))) {
        block = b;
        best = d;
        sample = std::move(s);
      }
    }
    if (!best) {
      ctx.delimiter = ',';
      ctx.Fail(1, 0, "expected a delimited table (one of TAB ; , |) with at least 2 columns, found none; "
                     "use --delimiter or --format");
    }
    ctx.delimiter = best;
  }
  if (block.width < 2) ctx.Fail(1, 0, "expected at least 2 columns separated by " + Shown(ctx.delimiter) + ", found 1");
  // 2. Header row: the first row of that block, or after --skip lines.
  std::size_t header_index = block.start;
  if (ctx.opt.skip_lines >= 0) header_index = static_cast<std::size_t>(ctx.opt.skip_lines);
  // 3. Decimal separator, from the rows below the header.
  if (ctx.opt.decimal) {
    ctx.decimal = ctx.opt.decimal;
  } else if (ctx.delimiter == ',') {
    ctx.decimal = '.';
  } else {
    std::vector<std::vector<std::string>> body(sample.begin() + static_cast<std::ptrdiff_t>(std::min(header_index + 1, sample.size())), sample.end());
    bool mixed = false;
    std::string ex_dot, ex_comma;
    const char d = SniffDecimal(body, &mixed, &ex_dot, &ex_comma);
    if (mixed) {
      // Point at the first cell of the minority kind (sample rows are physical lines here).
      const std::string& ex = d == '.' ? ex_comma : ex_dot;
      const std::string& other = d == '.' ? ex_dot : ex_comma;
      ctx.decimal = d;
      for (std::size_t r = 0; r < body.size(); ++r)
        for (std::size_t c = 0; c < body[r].size(); ++c)
          if (TrimView(body[r][c]) == ex)
            ctx.Fail(header_index + 2 + r, c + 1,
                     "expected one decimal separator in the file, found \"" + ex + "\" here and \"" + other +
                         "\" elsewhere; use --decimal . or --decimal ,");
    }
    ctx.decimal = d ? d : '.';
  }
  // 4. The real pass.
  RowReader rows(ctx.src, ctx.delimiter, true);
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < header_index; ++i) {
    if (!rows.Next()) ctx.Fail(rows.line_number(), 0, "expected a header row after the skipped lines, found the end of the file");
    ++skipped;
  }
  // Skip blank and comment lines above the header.
  bool have = rows.Next();
  while (have && (rows.blank() || (!rows.line().empty() && rows.line()[0] == '#'))) {
    ++skipped;
    have = rows.Next();
  }
  if (!have) ctx.Fail(rows.line_number(), 0, "expected a header row, found the end of the file");
  ctx.ds.preamble_lines = skipped;
  if (skipped && ctx.opt.skip_lines < 0) ctx.Warn("skipped " + std::to_string(skipped) + " preamble line(s) above the header row (line " + std::to_string(rows.line_number()) + ")");
  const std::uint64_t header_line = rows.line_number();
  std::vector<std::string> raw(rows.fields().begin(), rows.fields().end());
  bool header = !ctx.opt.no_header;
  if (header) {
    bool any_text = false;
    for (const auto& c : raw) any_text = any_text || (!TrimView(c).empty() && !LooksNumeric(c, ctx.decimal));
    if (!any_text) {
      header = false;
      ctx.Warn("no header row (the first row is numeric); columns are named column1..column" + std::to_string(raw.size()));
    }
  }
  std::vector<std::string> names(raw.size()), units(raw.size());
  if (header) {
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (!SplitTrailingUnit(raw[i], &names[i], &units[i])) names[i] = std::string(TrimView(raw[i]));
    }
  }
  // 5. Trailing delimiter on every row (bad-input #19).
  bool trailing = header ? TrimView(raw.back()).empty() : false;
  if (trailing) {
    for (std::size_t r = header_index + 1; r < sample.size() && trailing; ++r)
      if (!Blank(sample[r]) && !TrimView(sample[r].back()).empty()) trailing = false;
  }
  if (trailing) {
    names.pop_back();
    units.pop_back();
    ctx.Warn("every row ends with a delimiter; the empty last column is dropped");
  }
  // The tool's own output.
  bool own = header && names.size() == std::size(kOwnHeader);
  for (std::size_t i = 0; own && i < names.size(); ++i) own = TrimView(raw[i]) == kOwnHeader[i];
  // The tool's own column names carry their SI unit in the name.
  for (std::size_t i = 0; header && i < names.size(); ++i)
    for (std::size_t k = 1; k < std::size(kOwnHeader); ++k)
      if (units[i].empty() && TrimView(raw[i]) == kOwnHeader[k]) units[i] = std::string(kOwnUnits[k]);
  // 6. Units row (bad-input #12).
  std::optional<std::vector<std::string>> first_data;
  std::uint64_t first_data_line = 0;
  std::uint64_t units_line = header_line;
  bool more = header && rows.Next();
  while (more && rows.blank()) more = rows.Next();
  if (more) {
    bool numeric = false, text = false;
    for (auto f : rows.fields()) {
      const std::string_view t = TrimView(f);
      if (t.empty()) continue;
      if (LooksNumeric(t, ctx.decimal) || IsMissingToken(t)) numeric = true; else text = true;
    }
    if (text && !numeric && !rows.blank()) {
      units_line = rows.line_number();
      for (std::size_t i = 0; i < names.size() && i < rows.size(); ++i) {
        const std::string u(TrimView(rows.field(i)));
        if (!u.empty()) units[i] = u;
      }
    } else {
      first_data.emplace(rows.fields().begin(), rows.fields().end());
      first_data_line = rows.line_number();
    }
  } else if (!header) {
    first_data = raw;
    first_data_line = header_line;
  }
  // 7. Steps: one, or split by the `step` column of the tool's own output.
  std::optional<StepBuilder> b;
  std::string current;
  int index = 0;
  std::size_t data_rows = 0;
  auto add = [&](const std::vector<std::string_view>& fields, std::uint64_t line) {
    ++data_rows;
    if (own) {
      const std::string_view s = TrimView(fields.empty() ? std::string_view() : fields[0]);
      if (!b || s != current) {
        if (b) ctx.ds.steps.push_back(b->Finish());
        current = std::string(s);
        int k = 0;
        for (char c : s) {
          if (c < '0' || c > '9' || k > 100000000) ctx.Fail(line, 1, "expected a step number in column \"step\", found \"" + std::string(s) + "\"");
          k = k * 10 + (c - '0');
        }
        if (s.empty()) ctx.Fail(line, 1, "expected a step number in column \"step\", found an empty cell");
        b.emplace(ctx, k, "step " + current, line);
        b->SetColumns(names, units, units_line, false, {0});
      }
    } else if (!b) {
      b.emplace(ctx, ++index, "data", header_line);
      b->SetColumns(names, units, units_line, false);
    }
    b->AddRow(fields, line, true);
  };
  if (first_data) {
    std::vector<std::string_view> v(first_data->begin(), first_data->end());
    add(v, first_data_line);
  }
  // The common row goes straight to the builder (AddPlainRow) when it belongs to the current
  // step: any row of a plain CSV, a row of the tool's own output that starts with the current
  // step's number and the delimiter (others, and every row it hands back, take `add`).
  auto same_step = [&](std::string_view line) {
    return !own || (line.size() > current.size() && line[current.size()] == ctx.delimiter &&
                    line.compare(0, current.size(), current) == 0);
  };
  while (rows.Next()) {
    if (rows.blank()) continue;
    if (b && rows.plain() && ctx.src.padded() && same_step(rows.line()) && b->AddPlainRow(rows.line(), ctx.delimiter)) {
      ++data_rows;
      continue;
    }
    add(rows.fields(), rows.line_number());
  }
  if (!data_rows) ctx.Fail(units_line + 1, 0, "expected data rows after the header, found the end of the file");
  if (b) ctx.ds.steps.push_back(b->Finish());
}

}  // namespace twistfit::io
