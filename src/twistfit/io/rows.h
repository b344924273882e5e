// twistfit/io/rows.h — physical lines split into fields (RFC 4180 quoting, bad-input #17, #18).
//
// Contract: fields are split on one delimiter byte. A field that *starts* with '"' is quoted: it
// may contain the delimiter, '""' (one quote) and line breaks (the row then spans several
// physical lines); after its closing quote only the delimiter or the end of the line may follow
// (else InputError at the quote's line:field). A quote inside an unquoted field is kept as text.
// A quoted field still open at the end of the input is an InputError pointing at the line where
// it opened. Field views stay valid until the next call to Next().
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "twistfit/io/encoding.h"

namespace twistfit::io {

class RowReader {
 public:
  RowReader(LineSource& src, char delimiter, bool quotes) : src_(src), delim_(delimiter), quotes_(quotes) {}

  // Reads the next row. False at the end of the input.
  bool Next();

  std::string_view line() const { return line_; }  // the (first) physical line of the row
  std::uint64_t line_number() const { return line_no_; }
  // True when the row is line() split on the delimiter, nothing unquoted (no quote in the line,
  // or quotes off): a reader may then parse it straight from line() (StepBuilder::AddPlainRow).
  // Such a row is split only when its fields are first asked for.
  bool plain() const { return plain_; }
  const std::vector<std::string_view>& fields() const {
    if (unsplit_) SplitSimple(line_);
    return fields_;
  }
  std::size_t size() const { return fields().size(); }
  std::string_view field(std::size_t i) const { return i < size() ? fields_[i] : std::string_view(); }
  // True when the line is empty or holds only delimiters and spaces (bad-input #9; Excel pads
  // "blank" lines with TABs).
  bool blank() const {
    for (char c : line_)
      if (c != delim_ && c != ' ' && c != '\t') return false;
    return true;
  }
  char delimiter() const { return delim_; }
  void set_delimiter(char d) {
    fields();  // (the current row stays split on the old delimiter)
    delim_ = d;
  }
  LineSource& source() { return src_; }

 private:
  void SplitSimple(std::string_view line) const;
  LineSource& src_;
  char delim_;
  bool quotes_;
  bool plain_ = false;
  mutable bool unsplit_ = false;  // plain_ and fields_ not yet split from line_
  std::string_view line_;
  std::uint64_t line_no_ = 0;
  mutable std::vector<std::string_view> fields_;
  std::string joined_;   // physical lines of a multi-line row
  std::string unquoted_; // storage for unquoted field text
};

// Splits one line without quote handling (for sniffers).
void SplitSimple(std::string_view line, char delim, std::vector<std::string_view>* out);

// Removes spaces and TABs at both ends.
std::string_view TrimView(std::string_view s);

// Trimmed copies of fields[from..] (header rows outlive the row reader's buffers).
std::vector<std::string> TrimmedCopies(const std::vector<std::string_view>& fields, std::size_t from = 0);

}  // namespace twistfit::io
