// twistfit/common/format_writer.h — large text outputs (CSV) written in blocks.
//
// Contract: BlockWriter(path) collects text in one reused buffer of kBlockBytes and writes it
// out whenever the buffer is full, so memory stays flat however long the output, and numbers
// are formatted in place (FormatDoubleTo: shortest round-trip, no std::string per number).
// path "" or "-" is stdout: blocks go out as they fill (a consumer downstream of a pipe starts
// early; an error after the first block leaves the rows before it on stdout, as a stream
// does). Any other path is an AtomicFile: Commit() renames the finished file into place, and a
// writer destroyed without Commit() (an exception) leaves no output file behind.
// With kWholeOutput, stdout too gets nothing before Commit(): the blocks go to an unnamed
// temporary file (in $TMPDIR or /tmp; memory stays flat) that Commit() copies to stdout, so an
// error mid-way leaves stdout empty, as it leaves no file (convert: rows stream from the reader,
// and a bad row near the end must not leave the rows before it on stdout).
// Throws std::runtime_error naming the path on a write error (stdout: none, as before).
#pragma once

#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "twistfit/common/atomic_file.h"
#include "twistfit/common/format.h"

namespace twistfit {

class BlockWriter {
 public:
  static constexpr std::size_t kBlockBytes = std::size_t{1} << 16;
  static constexpr std::size_t kSlack = 256;  // room past a full block: a Put of up to this never splits

  enum Stdout { kStreamed, kWholeOutput };
  explicit BlockWriter(const std::string& path, Stdout mode = kStreamed);
  ~BlockWriter();
  BlockWriter(const BlockWriter&) = delete;
  BlockWriter& operator=(const BlockWriter&) = delete;

  void Put(char c) {
    Reserve(1);
    *end_++ = c;
  }
  void Put(std::string_view s) {  // short ones (cells, separators) in line, without a call
    if (s.size() > kSlack) return PutLarge(s);
    Reserve(s.size());
    std::memcpy(end_, s.data(), s.size());
    end_ += s.size();
  }
  void PutDouble(double v) {  // FormatDouble(v)
    Reserve(kFormatDoubleChars);
    end_ = FormatDoubleTo(end_, v);
  }
  // A row written in place: Room(n) returns where at least n bytes (n <= kBlockBytes) may be written;
  // Done(end) keeps what was written up to `end`. One check per row instead of one per cell.
  char* Room(std::size_t n) {
    Reserve(n);
    return end_;
  }
  void Done(char* end) { end_ = end; }
  void Commit();  // writes what is left; a file output is renamed into place

 private:
  void Reserve(std::size_t n) {
    if (static_cast<std::size_t>(limit_ - end_) < n) Flush();
  }
  void Flush();
  void PutLarge(std::string_view s);  // more than kSlack bytes: the buffer flushed, then s written directly
  void Emit(std::string_view s);  // to the file, the spool or stdout, unbuffered
  std::unique_ptr<char[]> buf_;
  char* end_;
  char* limit_;
  std::optional<AtomicFile> file_;  // empty: stdout
  int spool_ = -1;                  // kWholeOutput to stdout: the unnamed temporary file
};

}  // namespace twistfit
