// Malvern/Netzsch Kinexus rSpace CSV: ';', decimal ',', "Name(unit)" headers, steps given by the
// "Action Name" column (../shared/docs/formats.md 3). Rows are kept in file order.
#include <string>
#include <vector>

#include "twistfit/io/internal.h"

namespace twistfit::io {

void ReadRspace(ReadContext& ctx) {
  ctx.delimiter = ctx.opt.delimiter ? ctx.opt.delimiter : ';';
  bool mixed = false;
  const char d = SniffDecimal(SampleRows(ctx, ctx.delimiter, 400), &mixed, nullptr, nullptr);
  ctx.decimal = ctx.opt.decimal ? ctx.opt.decimal : (d ? d : ',');
  RowReader rows(ctx.src, ctx.delimiter, true);
  if (!rows.Next()) ctx.Fail(1, 0, "expected an rSpace header row, found the end of the file");
  const std::uint64_t header_line = rows.line_number();
  std::vector<std::string> names, units;
  int action = -1;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::string n, u;
    if (!SplitTrailingUnit(rows.field(i), &n, &u)) n = std::string(TrimView(rows.field(i)));
    if (NormalizeName(n) == "action name") action = static_cast<int>(i);
    names.push_back(n);
    units.push_back(u);
  }
  if (action < 0) ctx.Fail(header_line, 1, "expected an \"Action Name\" column in the rSpace header, found none");
  std::optional<StepBuilder> b;
  std::string current;
  int index = 0;
  while (rows.Next()) {
    if (rows.blank()) continue;
    const std::string_view a = TrimView(rows.field(static_cast<std::size_t>(action)));
    if (!b || a != current) {
      if (b) ctx.ds.steps.push_back(b->Finish());
      current = std::string(a);
      b.emplace(ctx, ++index, current, rows.line_number());
      b->SetColumns(names, units, header_line, false, {action});
    }
    b->AddRow(rows.fields(), rows.line_number(), true);
  }
  if (b) ctx.ds.steps.push_back(b->Finish());
  if (!index) ctx.Fail(header_line + 1, 0, "expected data rows after the rSpace header, found the end of the file");
}

}  // namespace twistfit::io
