// twistfit/io/line_scan.h — the line scan, and LineSource's common line inline (not installed;
// encoding.h is the contract). Included by encoding.cc and by the row reader (rows.cc), so that
// a data row's line costs no call and none of the general path's cases.
#pragma once

#include <cstddef>
#include <string_view>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "twistfit/io/encoding.h"

namespace twistfit::io {

namespace internal {
// The first '\n' or '\r' in [p, e), or e: 16 bytes per step with SSE2 (every x86-64), so that
// a line costs one pass over its bytes and no library call (memchr per line and a separate
// look-ahead for '\r' were a fifth of inspect).
inline const char* FindLineEnd(const char* p, const char* e) {
#if defined(__SSE2__)
  const __m128i nl = _mm_set1_epi8('\n'), cr = _mm_set1_epi8('\r');
  for (; e - p >= 16; p += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    const int m = _mm_movemask_epi8(_mm_or_si128(_mm_cmpeq_epi8(v, nl), _mm_cmpeq_epi8(v, cr)));
    if (m != 0) return p + __builtin_ctz(static_cast<unsigned>(m));
  }
#endif
  for (; p != e; ++p)
    if (*p == '\n' || *p == '\r') return p;
  return e;
}
}  // namespace internal

// Window mode, the common line: ended by '\n' or CRLF within the window, with kLinePad bytes
// after its end there, not to be transcoded: what Next()'s general path gives for it, without
// its cases (lone CR, refills, long lines, cp1252, the end of the text). CRLF is taken here too:
// exports written on Windows (most instrument PCs) end every line so, and the general path
// scanned such a line a second time.
inline bool LineSource::NextCommon(std::string_view* line) {
  if (fd_ < 0 || cp1252_) return false;
  const char* const b = window_.data() + (pos_ - win_lo_);
  const char* const we = window_.data() + win_len_;
  if (we - b <= static_cast<std::ptrdiff_t>(refill_below_)) return false;
  const char* const hit = internal::FindLineEnd(b, we);
  if (we - hit <= static_cast<std::ptrdiff_t>(kLinePad) || hit - b > static_cast<std::ptrdiff_t>(kMaxLineBytes))
    return false;
  std::size_t terminator = 1;
  if (*hit == '\n') {
    seen_lf_ = 1;
  } else if (hit[1] == '\n') {  // (*hit is '\r'; hit[1] is in the window: kLinePad bytes follow)
    seen_crlf_ = 1;
    terminator = 2;
  } else {
    return false;  // a lone CR: the general path
  }
  *line = std::string_view(b, static_cast<std::size_t>(hit - b));
  pos_ += line->size() + terminator;
  ++line_no_;
  padded_ = true;
  return true;
}

}  // namespace twistfit::io
