#include "twistfit/io/encoding.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "twistfit/common/error.h"
#include "twistfit/io/line_scan.h"

namespace twistfit::io {
namespace {

constexpr std::size_t kSniffBytes = 64 * 1024;

bool ValidUtf8(std::string_view s, bool allow_truncated_tail) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = p[i];
    if (c < 0x80) { ++i; continue; }
    std::size_t len = 0;
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3;
    else if (c >= 0xF0 && c <= 0xF4) len = 4;
    else return false;
    if (i + len > n) return allow_truncated_tail;
    for (std::size_t k = 1; k < len; ++k)
      if ((p[i + k] & 0xC0) != 0x80) return false;
    i += len;
  }
  return true;
}

std::string TranscodeUtf16(std::string_view b, bool big_endian) {
  std::string out;
  out.reserve(b.size() / 2 + 16);
  const auto* p = reinterpret_cast<const unsigned char*>(b.data());
  const std::size_t n = b.size() / 2;
  auto unit = [&](std::size_t i) -> std::uint32_t {
    return big_endian ? (std::uint32_t{p[2 * i]} << 8) | p[2 * i + 1]
                      : (std::uint32_t{p[2 * i + 1]} << 8) | p[2 * i];
  };
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t u = unit(i);
    if (u >= 0xD800 && u <= 0xDBFF && i + 1 < n) {
      const std::uint32_t lo = unit(i + 1);
      if (lo >= 0xDC00 && lo <= 0xDFFF) {
        u = 0x10000 + ((u - 0xD800) << 10) + (lo - 0xDC00);
        ++i;
      } else {
        u = 0xFFFD;
      }
    } else if (u >= 0xD800 && u <= 0xDFFF) {
      u = 0xFFFD;
    }
    AppendUtf8(out, u);
  }
  if (b.size() % 2) AppendUtf8(out, 0xFFFD);  // odd trailing byte
  return out;
}

}  // namespace

std::string_view EncodingName(Encoding e) {
  switch (e) {
    case Encoding::kUtf8: return "utf-8";
    case Encoding::kUtf8Bom: return "utf-8-bom";
    case Encoding::kUtf16Le: return "utf-16le";
    case Encoding::kUtf16Be: return "utf-16be";
    case Encoding::kCp1252: return "cp1252";
  }
  return "utf-8";
}

void AppendUtf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::uint32_t Cp1252ToUnicode(unsigned char b) {
  static constexpr std::uint16_t k80[32] = {
      0x20AC, 0x0081, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
      0x2039, 0x0152, 0x008D, 0x017D, 0x008F, 0x0090, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
      0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0x009D, 0x017E, 0x0178};
  if (b >= 0x80 && b < 0xA0) return k80[b - 0x80];
  return b;
}

EncodingInfo DetectEncoding(std::string_view bytes, const std::string& path) {
  EncodingInfo info;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() >= 3 && p[0] == 0xEF && p[1] == 0xBB && p[2] == 0xBF) {
    info.encoding = Encoding::kUtf8Bom;
    info.bom_bytes = 3;
  } else if (bytes.size() >= 2 && p[0] == 0xFF && p[1] == 0xFE) {
    info.encoding = Encoding::kUtf16Le;
    info.bom_bytes = 2;
    return info;
  } else if (bytes.size() >= 2 && p[0] == 0xFE && p[1] == 0xFF) {
    info.encoding = Encoding::kUtf16Be;
    info.bom_bytes = 2;
    return info;
  }
  const std::string_view head = bytes.substr(info.bom_bytes, kSniffBytes);
  const std::size_t nul = head.find('\0');
  if (nul != std::string_view::npos) {
    // UTF-16 without BOM: NULs in (nearly) every other byte of mostly-ASCII text.
    if (info.bom_bytes == 0 && head.size() >= 4) {
      std::size_t even = 0, odd = 0;
      for (std::size_t i = 0; i + 1 < head.size(); i += 2) {
        even += head[i] == '\0';
        odd += head[i + 1] == '\0';
      }
      const std::size_t pairs = head.size() / 2;
      if (odd * 10 >= pairs * 9 && even == 0) { info.encoding = Encoding::kUtf16Le; return info; }
      if (even * 10 >= pairs * 9 && odd == 0) { info.encoding = Encoding::kUtf16Be; return info; }
    }
    const std::size_t off = info.bom_bytes + nul;
    const std::uint64_t line = 1 + static_cast<std::uint64_t>(
                                       std::count(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(off), '\n'));
    throw InputError({path, line, 0}, "expected a text export, found a NUL byte at byte offset " +
                                          std::to_string(off) + " (binary file?)");
  }
  if (info.encoding == Encoding::kUtf8 && !ValidUtf8(head, head.size() < bytes.size()))
    info.encoding = Encoding::kCp1252;
  return info;
}

LineSource::LineSource(std::string_view bytes, EncodingInfo enc, std::string path)
    : path_(std::move(path)) {
  const std::string_view body = bytes.substr(std::min(enc.bom_bytes, bytes.size()));
  if (enc.encoding == Encoding::kUtf16Le || enc.encoding == Encoding::kUtf16Be) {
    owned_ = TranscodeUtf16(body, enc.encoding == Encoding::kUtf16Be);
    text_ = owned_;
  } else {
    text_ = body;
  }
  cp1252_ = enc.encoding == Encoding::kCp1252;
}

bool LineSource::AtEnd() const {
  for (std::size_t i = pos_; i < text_.size(); ++i) {
    const char c = text_[i];
    if (c != '\n' && c != '\r' && c != ' ' && c != '\t') return false;
  }
  return true;
}


void LineSource::set_file(int fd, std::size_t offset, std::size_t window) {
  if (fd < 0 || !owned_.empty()) return;  // (UTF-16: transcoded in memory)
  fd_ = fd;
  file_offset_ = offset;
  window_.assign(std::max<std::size_t>(window, 64), '\0');
  refill_below_ = std::min<std::size_t>(1024, window_.size() / 4);
  win_lo_ = pos_;
  win_len_ = 0;
}

void LineSource::Refill() {
  const std::size_t keep = WindowEnd() - pos_;  // the current line so far
  if (keep > window_.size() / 2) window_.resize(window_.size() * 2);  // a long line: room to read on
  std::memmove(window_.data(), window_.data() + (pos_ - win_lo_), keep);
  win_lo_ = pos_;
  win_len_ = keep;
  const std::size_t want = std::min(window_.size() - keep, text_.size() - WindowEnd());
  for (std::size_t got = 0; got < want;) {
    const ssize_t r = ::pread(fd_, window_.data() + win_len_, want - got, static_cast<off_t>(file_offset_ + WindowEnd()));
    if (r <= 0) {
      if (r < 0 && errno == EINTR) continue;
      throw InputError({path_, line_no_ + 1, 0}, std::string("expected to read the file to its end, found ") +
                                                     (r < 0 ? std::strerror(errno) : "it shorter (changed while being read?)"));
    }
    got += static_cast<std::size_t>(r);
    win_len_ += static_cast<std::size_t>(r);
  }
}

std::size_t LineSource::FindEnd(std::size_t from, std::size_t limit) {
  while (true) {
    const std::size_t stop = std::min(limit, WindowEnd());
    const char* e = window_.data() + (stop - win_lo_);
    const char* hit = internal::FindLineEnd(window_.data() + (from - win_lo_), e);
    if (hit != e || stop == limit) return win_lo_ + static_cast<std::size_t>(hit - window_.data());
    from = stop;
    Refill();
  }
}

bool LineSource::Next(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t n = text_.size();
  // Looked for one byte past the longest allowed line: not found there means a line too long
  // (or the last line of the text, without a terminator).
  const std::size_t limit = std::min(n, pos_ + kMaxLineBytes + 1);
  const char* base = text_.data();  // text_[lo, hi) is at base[0, hi - lo)
  std::size_t lo = 0, hi = n, end;
  if (fd_ < 0) {
    end = static_cast<std::size_t>(internal::FindLineEnd(base + pos_, base + limit) - base);
  } else {
    if (WindowEnd() < n && WindowEnd() - pos_ < refill_below_) Refill();  // (so that most lines are padded())
    end = FindEnd(pos_, limit);
    if (end + 1 == WindowEnd() && end + 1 < n) Refill();  // the byte after a '\r' decides CRLF
    base = window_.data();
    lo = win_lo_;
    hi = WindowEnd();
  }
  std::size_t next = end;
  if (end < limit) {
    if (base[end - lo] == '\n') {
      seen_lf_ = 1;
      next = end + 1;
    } else if (end + 1 < n && base[end + 1 - lo] == '\n') {
      seen_crlf_ = 1;  // CRLF
      next = end + 2;
    } else {
      seen_cr_ = 1;  // a lone CR ends this line
      next = end + 1;
    }
  }
  ++line_no_;
  if (end - pos_ > kMaxLineBytes) {
    throw InputError({path_, line_no_, 0}, "expected lines of at most " + std::to_string(kMaxLineBytes) +
                                               " bytes, found a longer line (binary file or runaway field?)");
  }
  std::string_view raw(base + (pos_ - lo), end - pos_);
  pos_ = next;
  padded_ = end + kLinePad <= hi;
  if (cp1252_) {
    bool high = false;
    for (char c : raw)
      if (static_cast<unsigned char>(c) >= 0x80) { high = true; break; }
    if (high) {
      scratch_.clear();
      for (char c : raw) AppendUtf8(scratch_, Cp1252ToUnicode(static_cast<unsigned char>(c)));
      raw = scratch_;
      padded_ = false;
    }
  }
  *line = raw;
  return true;
}

}  // namespace twistfit::io
