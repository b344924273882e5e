// twistfit/io/number.h — the number parser for data cells (bad-input #21-#23).
//
// Contract: ParseNumber is locale-free (std::from_chars), trims spaces and TABs, allows one
// leading '+', requires the whole cell to be consumed, and accepts ".5", "5.", "1E-0",
// "1.5E+3", "4,75275E+003" (with decimal ','). With decimal ',' a '.' in the cell is an error
// (no thousands separators). Hex ("0x1A"), dates and words are kBad.
// Missing cells: empty, whitespace-only and the tokens of IsMissingToken -> kMissing (never 0).
// "inf", "Infinity" and overflow (1e999) -> kNonFinite; underflow (1e-400) -> kUnderflow with
// the value rounded to 0 or a subnormal.
#pragma once

#include <string_view>

namespace twistfit::io {

enum class NumberStatus { kOk, kMissing, kBad, kNonFinite, kUnderflow };

NumberStatus ParseNumber(std::string_view cell, char decimal, double* out);

// pandas' default NA set plus "--" (case-insensitive): "", "#N/A", "N/A", "NA", "NULL", "NaN",
// "None", "n/a", "-nan", "1.#IND", "1.#QNAN", "<NA>", "#NA", "--", ...
bool IsMissingToken(std::string_view trimmed);

// True when the cell parses as a finite number (used by the sniffers).
bool LooksNumeric(std::string_view cell, char decimal);

}  // namespace twistfit::io
