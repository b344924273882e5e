// twistfit/common/format.h — numbers for machines, and numbers for people.
//
// Contract: FormatDouble(v) is the shortest decimal string that std::from_chars parses back to
// exactly v (std::to_chars, shortest round-trip): for CSV, JSON and anything parsed again.
// FormatDoubleTo(out, v) writes the same characters at `out` (kFormatDoubleChars bytes must be
// free; no terminator) and returns the end: for output written in bulk (format_writer.h), with
// no std::string per number.
// FormatDecimalTo(out, v) writes the same characters as FormatDoubleTo, faster when v is the
// double of a decimal of at most 15 significant digits (values read from files; fastest up to 8),
// slower (by two multiplications and two divisions: the 8- and the 15-digit checks) when it is
// not (most computed values): for convert.
// FormatCellsTo(out, v, n, memo) writes a row's numbers "v[0],v[1],...,v[n-1]" (FormatDoubleTo's
// text each; n <= RowMemo::kCells, n x (kFormatDoubleChars + 1) bytes free) and returns the end;
// FormatDecimalCellsTo(out, v, n, memo, computed) writes ",v[0],...,v[n-1]" with FormatDecimalTo's
// text, FormatDoubleTo's for cell i when bit i of `computed` is set, and nothing for a NaN (a
// missing value): the same characters either way. One call a row (predict, convert), and a cell
// whose bits are those of its column in the row before (memo: one per table, used with one of
// the two functions only: a NaN's text differs) is that row's text copied, not formatted again
// (a constant rate, a saturated torque, a missing channel).
// FormatRowBlockTo(out, block, rows, n, memo) writes `rows` (<= RowMemo::kBlockRows) rows of n
// cells, each as FormatCellsTo writes it and a '\n', from a column-major block: cell j of row r
// at block[j * RowMemo::kBlockRows + r]; the same bytes as `rows` calls of FormatCellsTo (the memo
// carries from block to block; rows x (n x (kFormatDoubleChars + 1) + 1) bytes free). For a table
// written a block of rows at a time (predict): the lanes' copy takes a column's numbers together.
// FormatHuman(v) rounds to 6 significant digits (printf "%.6g") and writes the exponent without
// '+' and leading zeros: 4.9999999999999996e-06 -> "5e-6", 999999999.9999993 -> "1e9",
// 0.0010000000000000002 -> "0.001", 3.42e6 -> "3.42e6", 6658 -> "6658": for messages, warnings
// and tables a person reads. Non-finite values print as "nan", "inf", "-inf" in all three.
// FormatSignificant(v, d) is printf "%.*g" with d significant digits, exponent as printf writes
// it (1.234e+06): short numbers in notes, tables and plot labels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace twistfit {

// The longest shortest-round-trip double is 24 characters ("-2.2250738585072014e-308");
// FormatDoubleTo copies digits in fixed 16- and 17-byte blocks, which may reach 34 bytes past
// `out` (bytes past the returned end are scratch).
inline constexpr std::size_t kFormatDoubleChars = 48;

char* FormatDoubleTo(char* out, double v);
char* FormatDecimalTo(char* out, double v);
std::string FormatDouble(double v);

// Which copy of FormatCellsTo's code writes a table's rows (the same bytes from each):
// kBest, the fastest the CPU has; kPortable, the scalar code; kLanes512, up to 8 numbers' digits
// in the 8 lanes of one AVX-512 register; kLanes256, the same in two AVX2 registers of 4 lanes
// (format_lanes.h; tests force each copy, and skip one the CPU lacks: FormatCopyAvailable).
enum class FormatCopy : std::uint8_t { kBest, kPortable, kLanes512, kLanes256 };
bool FormatCopyAvailable(FormatCopy copy);

// Per column: the bits of the last value written and its text (up to 24 characters; 32 bytes are
// copied). Starts as +0, "0", which both cell functions print for +0. `copy`: FormatCellsTo's copy.
struct RowMemo {
  static constexpr std::size_t kCells = 8, kBlockRows = 8;
  std::uint64_t bits[kCells] = {};
  std::uint32_t len[kCells] = {1, 1, 1, 1, 1, 1, 1, 1};
  char text[kCells][32] = {"0", "0", "0", "0", "0", "0", "0", "0"};
  FormatCopy copy = FormatCopy::kBest;
};
char* FormatCellsTo(char* out, const double* v, std::size_t n, RowMemo& memo);
char* FormatDecimalCellsTo(char* out, const double* v, std::size_t n, RowMemo& memo, unsigned computed);
char* FormatRowBlockTo(char* out, const double* block, std::size_t rows, std::size_t n, RowMemo& memo);
std::string FormatHuman(double v);
std::string FormatSignificant(double v, int digits);

}  // namespace twistfit
