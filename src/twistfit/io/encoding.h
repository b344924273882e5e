// twistfit/io/encoding.h — byte-order marks, encodings and line splitting.
//
// Contract:
// - DetectEncoding looks at the BOM, then at the first 64 KiB: UTF-16 without BOM is recognised
//   by NULs in every other byte; a NUL anywhere else means "not a text file" (InputError with the
//   line and byte offset); bytes >= 0x80 that are not valid UTF-8 mean cp1252 (a superset of the
//   printable Latin-1 range).
// - LineSource hands out physical lines as UTF-8 without their terminator. "\n", "\r\n" and a
//   lone "\r" each end one line (bad-input #5, #6); a missing final newline is fine (#7).
//   UTF-8/cp1252 input is read in place (views into the caller's bytes, or, for a file, into a
//   window that moves along: set_file; cp1252 lines transcoded one at a time), so memory does
//   not grow with the file; UTF-16 input is transcoded once. A line is valid until the next
//   call to Next().
// - A physical line longer than kMaxLineBytes is an InputError naming the line (#24).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace twistfit::io {

enum class Encoding { kUtf8, kUtf8Bom, kUtf16Le, kUtf16Be, kCp1252 };

// "utf-8", "utf-8-bom", "utf-16le", "utf-16be", "cp1252" (the names used in Dataset::encoding).
std::string_view EncodingName(Encoding e);

struct EncodingInfo {
  Encoding encoding = Encoding::kUtf8;
  std::size_t bom_bytes = 0;
};

// Throws InputError(path:line: ...) for binary input (NUL bytes outside UTF-16).
EncodingInfo DetectEncoding(std::string_view bytes, const std::string& path);

// Appends the UTF-8 encoding of code point `cp` to `out`.
void AppendUtf8(std::string& out, std::uint32_t cp);

// cp1252 byte -> Unicode code point (undefined bytes map to themselves, as Latin-1 does).
std::uint32_t Cp1252ToUnicode(unsigned char b);

inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;  // 1 MiB

class LineSource {
 public:
  // `bytes` must outlive the source. `path` is used in error messages.
  LineSource(std::string_view bytes, EncodingInfo enc, std::string path);
  // For a file whose mapping `bytes` is: read the text with pread() from `fd` (where it starts at
  // byte `offset`, after the BOM) into a window of `window` bytes that moves along, instead of
  // through the mapping. On this machine (a VM) the first touch of each mapped page-cache page
  // costs ~2.5 us (55-70 ms for 100 MB even after MADV_POPULATE_READ; a second pass 4 ms), the
  // kernel's copy into a small reused buffer ~27 ms for the 100 MB. The lines are the same
  // bytes, as views into the window; remaining() and AtEnd() still look at the mapping (only
  // its first MB or two is ever touched: the sniffers, a step's size hint). Resident memory is
  // the window, not the file. No effect on UTF-16 text (transcoded into memory once).
  void set_file(int fd, std::size_t offset, std::size_t window = kWindowBytes);
  static constexpr std::size_t kWindowBytes = std::size_t{256} << 10;
  LineSource(const LineSource&) = delete;  // text_ may view owned_
  LineSource& operator=(const LineSource&) = delete;

  // Next physical line (UTF-8, terminator removed). False at end of input.
  bool Next(std::string_view* line);
  // Next() for the common line of window mode, inline where line_scan.h is included (the row
  // reader): true when it returned the next line as Next() would; false: Next() decides.
  bool NextCommon(std::string_view* line);
  std::uint64_t line_number() const { return line_no_; }  // of the last line returned
  bool mixed_endings() const { return (seen_lf_ + seen_crlf_ + seen_cr_) > 1; }
  const std::string& path() const { return path_; }
  // The text not yet returned (UTF-8 or cp1252 bytes), for size estimates.
  std::string_view remaining() const { return text_.substr(pos_ < text_.size() ? pos_ : text_.size()); }
  // True when only line breaks and spaces remain (the last line returned ends the data).
  bool AtEnd() const;
  // True when the line returned last is a view into the text followed by at least kLinePad
  // readable bytes, the first of them its terminator ('\n' or '\r'): a scanner may then read
  // whole words past its end (StepBuilder::AddPlainRow). False for a transcoded cp1252 line and
  // for the lines at the very end of the text.
  bool padded() const { return padded_; }
  static constexpr std::size_t kLinePad = 32;

 private:
  // Window mode: the first '\n' or '\r' of text_[from, limit), or limit, reading more as needed.
  std::size_t FindEnd(std::size_t from, std::size_t limit);
  void Refill();  // window mode: keeps text_[pos_, window end), reads the bytes after it
  std::size_t WindowEnd() const { return win_lo_ + win_len_; }
  std::string_view text_;   // UTF-8 or cp1252 text (after the BOM / after transcoding)
  std::string owned_;       // UTF-16 transcoded to UTF-8
  std::string scratch_;     // one cp1252 line transcoded
  bool cp1252_ = false;
  bool padded_ = false;
  int fd_ = -1;                 // window mode (set_file)
  std::size_t file_offset_ = 0;
  std::string window_;          // text_[win_lo_, win_lo_ + win_len_)
  std::size_t win_lo_ = 0, win_len_ = 0;
  std::size_t refill_below_ = 0;  // a window with fewer bytes left than this is refilled before a line
  std::size_t pos_ = 0;
  std::uint64_t line_no_ = 0;
  int seen_lf_ = 0, seen_crlf_ = 0, seen_cr_ = 0;
  std::string path_;
};

}  // namespace twistfit::io
