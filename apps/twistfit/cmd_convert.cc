// twistfit convert FILE [--step N|NAME] [-o OUT.csv]: a tidy SI table (../shared/docs/cli.md "convert").
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "read_options.h"
#include "twistfit/common/error.h"
#include "twistfit/common/format.h"
#include "twistfit/common/format_writer.h"
#include "twistfit/io/reader.h"

namespace twistfit::cli {

namespace {

struct ConvertOptions {
  std::string file;
  std::string out = "-";
  io::ReadOptions read;
  std::string delimiter, decimal;
};

bool HasTorque(const io::Step& s) {
  for (const auto& c : s.columns)
    if (c.used && c.quantity == io::Quantity::kTorque) return true;
  return false;
}

// The rows of every kept step with torque, into the CSV as the reader hands them over (memory
// stays flat however long the file).
class CsvRows : public io::RowSink {
 public:
  explicit CsvRows(BlockWriter& out) : out_(out) {}
  void Rows(const io::RowChunk& c) override {
    if (c.step.index != index_) {
      index_ = c.step.index;
      index_text_ = std::to_string(index_);
      torque_ = HasTorque(c.step);
    }
    if (!torque_) return;
    const std::size_t row_bytes = index_text_.size() + 5 * (kFormatDoubleChars + 1) + 1;
    // Read values are mostly short decimals (FormatDecimalTo); a derived velocity is computed and
    // printed as one (FormatDoubleTo) instead of failing the 15-digit check first: the same bytes
    // (common/format.h). A missing channel or value is an empty cell.
    const unsigned computed = c.step.angular_velocity_derived ? 1u << 2 : 0u;
    const double* channels[] = {c.time_s, c.angle_rad, c.angular_velocity_rad_s, c.torque_Nm, c.normal_force_N};
    for (std::size_t i = 0; i < c.rows; ++i) {  // one row in place (format_writer.h Room / Done)
      double cells[5];
      for (std::size_t k = 0; k < 5; ++k) cells[k] = channels[k] ? channels[k][i] : NAN;
      char* w = out_.Room(row_bytes);
      std::memcpy(w, index_text_.data(), index_text_.size());
      w = FormatDecimalCellsTo(w + index_text_.size(), cells, 5, memo_, computed);
      *w++ = '\n';
      out_.Done(w);
    }
  }

 private:
  BlockWriter& out_;
  int index_ = 0;
  std::string index_text_;
  bool torque_ = false;
  RowMemo memo_;  // a constant rate or force, a missing channel: copied from the row before
};

// --step named a step without a torque column: say which columns it has and which steps have torque.
[[noreturn]] void NoTorque(const io::Dataset& ds, const io::Step& s) {
  std::string cols, with;
  for (const auto& c : s.columns) cols += (cols.empty() ? "\"" : ", \"") + c.name + "\"";
  for (const auto& t : ds.steps)
    if (HasTorque(t)) with += (with.empty() ? "" : ", ") + std::to_string(t.index);
  throw InputError({ds.path, 0, 0}, "--step " + std::to_string(s.index) + ": expected a torque column in step " +
                                        std::to_string(s.index) + " (" + s.name + "), found none; its columns: " + cols +
                                        (with.empty() ? "; no step of the file has torque"
                                                      : "; steps with torque: " + with) +
                                        " (or name the column with --torque-column)");
}

int RunConvert(ConvertOptions& o) {
  CheckOutputPaths({{"-o", o.out}});
  FinishReadOptions(&o.read, o.delimiter, o.decimal);
  // Rows go out in blocks (format_writer.h) as they are read; the file (or stdout) gets them
  // only when the whole input was read without error.
  BlockWriter csv(o.out, BlockWriter::kWholeOutput);
  csv.Put("step,time_s,angle_rad,angular_velocity_rad_s,torque_Nm,normal_force_N\n");
  CsvRows rows(csv);
  o.read.sink = &rows;
  const io::Dataset ds = io::ReadFile(o.file, o.read);
  if (!o.read.step.empty())  // the step asked for must have torque (before any warning about the file)
    for (const auto& s : ds.steps)
      if (s.streamed && !HasTorque(s)) NoTorque(ds, s);
  PrintWarnings(ds);
  std::size_t written = 0;
  for (const auto& s : ds.steps) {
    if (!s.streamed || !HasTorque(s)) continue;
    std::fprintf(stderr, "%s: step %d \"%s\": %zu rows%s\n", ds.path.c_str(), s.index, s.name.c_str(), s.rows,
                 s.angular_velocity_derived ? " (angular velocity derived from angle and time)" : "");
    ++written;
  }
  if (!written)
    throw InputError({ds.path, 0, 0}, "expected at least one step with a torque column, found none (" +
                                          std::to_string(ds.steps.size()) +
                                          " step(s); see `twistfit inspect`, or name the torque column with --torque-column)");
  csv.Commit();
  return 0;
}

}  // namespace

void SetupConvert(CLI::App* sub, int* exit_code) {
  auto o = std::make_shared<ConvertOptions>();
  sub->add_option("FILE", o->file, "Rheometer export (- for standard input)")->required();
  sub->add_option("--step", o->read.step, "Step number (1-based, file order) or exact name; default: every step with torque");
  sub->add_option("-o,--output", o->out, "Output CSV (default: stdout); written atomically");
  AddReadOptions(sub, &o->read, &o->delimiter, &o->decimal);
  sub->callback([o, exit_code] { *exit_code = RunConvert(*o); });
}

}  // namespace twistfit::cli
