// TA Instruments TRIOS: text/CSV export ("[step]" blocks) and "Export to LIMS" (../shared/docs/formats.md 1a-1c).
#include <string>
#include <vector>

#include "twistfit/io/internal.h"

namespace twistfit::io {
namespace {

bool IsStepMarker(std::string_view line, bool exact_case_lims) {
  const std::string_view t = TrimView(line);
  if (t.size() < 6) return false;
  std::string_view head = t.substr(0, 6);
  if (exact_case_lims) return head == "[Step]" && TrimView(t.substr(6)).find_first_not_of(",\t") == std::string_view::npos;
  std::string low(head);
  for (auto& c : low) c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  return low == "[step]" && t.substr(6).find_first_not_of(",\t ") == std::string_view::npos;
}

// The step's data end at a blank line or the next "[step]". Looked for in the first kLookAhead
// bytes only: scanning the rest of a one-step file touches every page of it before the reader
// hands any back (76 % of the page faults of inspect on a 100 MB file). A longer step gets the
// rest of the file as its hint, an upper bound that costs nothing (StepBuilder reserves from it;
// reserved pages that are never written are never resident).
constexpr std::size_t kLookAhead = std::size_t{1} << 20;

std::size_t StepSizeHint(std::string_view rest) {
  const std::string_view window = rest.substr(0, kLookAhead);
  const std::size_t end = std::min(window.find("\n\n"), window.find("\n[step]"));
  return end == std::string_view::npos ? rest.size() : end;
}

}  // namespace

void ReadTriosText(ReadContext& ctx) {
  RowReader rows(ctx.src, ctx.delimiter, /*quotes=*/ctx.delimiter == ',');
  int index = 0;
  bool pending = rows.Next();
  while (pending) {
    if (!IsStepMarker(rows.line(), false)) {
      if (index == 0 && rows.size() >= 2) AddMetadata(ctx, rows.field(0), rows.field(1));
      pending = rows.Next();
      continue;
    }
    const std::uint64_t marker_line = rows.line_number();
    // Step name, optional "Number of points", names row, units row.
    if (!rows.Next()) ctx.Fail(marker_line, 0, "expected a step name after [step], found the end of the file");
    std::string name(TrimView(rows.field(0)));
    if (!rows.Next()) ctx.Fail(rows.line_number(), 0, "expected a row of column names, found the end of the file");
    if (TrimView(rows.field(0)) == "Number of points" && !rows.Next())
      ctx.Fail(rows.line_number(), 0, "expected a row of column names, found the end of the file");
    const std::uint64_t names_line = rows.line_number();
    std::vector<std::string> names = TrimmedCopies(rows.fields());
    if (rows.blank()) ctx.Fail(names_line, 0, "expected a row of column names after the step name, found an empty line");
    if (!rows.Next()) ctx.Fail(names_line + 1, 0, "expected a row of units, found the end of the file");
    const std::uint64_t units_line = rows.line_number();
    std::vector<std::string> units = TrimmedCopies(rows.fields());
    ++index;
    StepBuilder b(ctx, index, name, names_line);
    // The units row may end early when the last units are empty.
    if (units.size() > names.size()) {
      bool extra_blank = true;
      for (std::size_t i = names.size(); i < units.size(); ++i) extra_blank = extra_blank && units[i].empty();
      if (!extra_blank)
        ctx.Fail(units_line, 0, "expected " + std::to_string(names.size()) + " units (one per column name), saw " +
                                    std::to_string(units.size()));
    }
    b.SetColumns(names, units, units_line, false);
    if (ctx.Wanted(index, name)) b.set_size_hint(StepSizeHint(ctx.src.remaining()));
    pending = false;
    while (rows.Next()) {
      if (rows.blank()) break;
      if (!rows.line().empty() && rows.line()[0] == '[') {  // the next "[step]" or another section
        pending = true;
        break;
      }
      if (rows.plain() && ctx.src.padded() && b.AddPlainRow(rows.line(), ctx.delimiter)) continue;
      b.AddRow(rows.fields(), rows.line_number(), true);
    }
    ctx.ds.steps.push_back(b.Finish());
    if (!pending) pending = rows.Next();
  }
}

void ReadTriosLims(ReadContext& ctx) {
  RowReader rows(ctx.src, '\t', false);
  int index = 0;
  std::optional<StepBuilder> b;
  std::string name;
  std::uint64_t step_line = 0, names_line = 0;
  long declared = -1;
  std::vector<std::string> names;
  auto finish = [&]() {
    if (b) {
      if (declared >= 0 && static_cast<std::size_t>(declared) != b->rows())
        ctx.Warn("step " + std::to_string(index) + " (" + name + "): \"Number of points\" says " +
                 std::to_string(declared) + ", found " + std::to_string(b->rows()) + " data points");
      ctx.ds.steps.push_back(b->Finish());
      b.reset();
    }
  };
  bool in_step = false;
  while (rows.Next()) {
    const std::string_view key = TrimView(rows.field(0));
    if (IsStepMarker(rows.line(), true)) {
      finish();
      in_step = true;
      step_line = rows.line_number();
      name.clear();
      names.clear();
      declared = -1;
      continue;
    }
    if (!key.empty() && key.front() == '[') {  // another section ends the step
      finish();
      in_step = false;
      continue;
    }
    if (!in_step) {
      if (index == 0 && rows.size() >= 2) AddMetadata(ctx, key, rows.field(1));
      continue;
    }
    if (key == "Step name") {
      name = std::string(TrimView(rows.field(1)));
    } else if (key == "Number of points") {
      declared = std::atol(std::string(TrimView(rows.field(1))).c_str());
    } else if (key == "Variables") {
      names_line = rows.line_number();
      names = TrimmedCopies(rows.fields());
      names[0] = "Variables";  // the label column
    } else if (key == "Units") {
      if (names.empty()) ctx.Fail(rows.line_number(), 1, "expected a \"Variables\" row before \"Units\", found \"Units\"");
      std::vector<std::string> units = TrimmedCopies(rows.fields());
      units[0].clear();
      ++index;
      if (name.empty()) name = "step " + std::to_string(index);
      b.emplace(ctx, index, name, names_line ? names_line : step_line);
      b->SetColumns(names, units, rows.line_number(), false, {0});
    } else if (key == "Data point") {
      if (!b) ctx.Fail(rows.line_number(), 1, "expected \"Variables\" and \"Units\" rows before the first \"Data point\", found \"Data point\"");
      b->AddRow(rows.fields(), rows.line_number(), true);
    }
  }
  finish();
}

}  // namespace twistfit::io
