#include "twistfit/io/rows.h"

#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "twistfit/common/error.h"
#include "twistfit/io/line_scan.h"

namespace twistfit::io {

std::string_view TrimView(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string> TrimmedCopies(const std::vector<std::string_view>& fields, std::size_t from) {
  std::vector<std::string> out;
  for (std::size_t i = from; i < fields.size(); ++i) out.emplace_back(TrimView(fields[i]));
  return out;
}

void SplitSimple(std::string_view line, char delim, std::vector<std::string_view>* out) {
  // 16 bytes per step (SSE2, every x86-64): one compare finds every delimiter of the block, each
  // ends a field. A line of 16 bytes or more ends with the block of its last 16 bytes, the bytes
  // already seen shifted out of the mask: no byte loop for the tail (it took ~5 instructions a
  // byte, a third of the split), and no byte read outside the line.
  out->clear();
  const char* p = line.data();
  const char* const e = p + line.size();
  const char* start = p;
#if defined(__SSE2__)
  if (line.size() >= 16) {
    const __m128i d = _mm_set1_epi8(delim);
    auto mask = [&](const char* at) {
      return static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(at)), d)));
    };
    auto fields = [&](const char* at, unsigned m) {  // the delimiters of m (bit i: byte at + i)
      while (m != 0) {
        const char* hit = at + __builtin_ctz(m);
        out->emplace_back(start, static_cast<std::size_t>(hit - start));
        start = hit + 1;
        m &= m - 1;
      }
    };
    for (; e - p >= 16; p += 16) fields(p, mask(p));
    if (p != e) fields(p, mask(e - 16) >> (16 - (e - p)));
    p = e;
  }
#endif
  for (; p != e; ++p) {
    if (*p == delim) {
      out->emplace_back(start, static_cast<std::size_t>(p - start));
      start = p + 1;
    }
  }
  out->emplace_back(start, static_cast<std::size_t>(e - start));
}

void RowReader::SplitSimple(std::string_view line) const {
  io::SplitSimple(line, delim_, &fields_);
  unsplit_ = false;
}


bool RowReader::Next() {
  std::string_view line;
  if (!src_.NextCommon(&line) && !src_.Next(&line)) return false;
  line_ = line;
  line_no_ = src_.line_number();
  plain_ = !quotes_ || std::memchr(line.data(), '"', line.size()) == nullptr;
  unsplit_ = plain_;  // (split when the fields are asked for)
  if (plain_) return true;
  // Quote-aware split. Field text goes to unquoted_; offsets are fixed up at the end because
  // unquoted_ may reallocate while it grows.
  joined_.assign(line.data(), line.size());
  unquoted_.clear();
  std::vector<std::pair<std::size_t, std::size_t>> spans;  // (offset, length) into unquoted_
  std::size_t i = 0;
  std::size_t field_no = 1;
  std::uint64_t field_line = line_no_;
  while (true) {
    const std::size_t start = unquoted_.size();
    if (i < joined_.size() && joined_[i] == '"') {
      const std::uint64_t open_line = src_.line_number();
      ++i;
      while (true) {
        if (i >= joined_.size()) {
          std::string_view more;
          if (!src_.Next(&more)) {
            throw InputError({src_.path(), open_line, field_no},
                             "expected a closing quote for the field opened here, found the end of the file");
          }
          if (joined_.size() + more.size() > kMaxLineBytes) {
            throw InputError({src_.path(), open_line, field_no},
                             "expected a closing quote within " + std::to_string(kMaxLineBytes) +
                                 " bytes of the field opened here, found none (runaway quote?)");
          }
          unquoted_ += '\n';
          joined_ += '\n';
          joined_.append(more.data(), more.size());
          continue;
        }
        const char c = joined_[i];
        if (c == '"') {
          if (i + 1 < joined_.size() && joined_[i + 1] == '"') {
            unquoted_ += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        unquoted_ += c;
        ++i;
      }
      if (i < joined_.size() && joined_[i] != delim_) {
        throw InputError({src_.path(), field_line, field_no},
                         std::string("expected a delimiter or the end of the line after a closing quote, found '") +
                             joined_[i] + "'");
      }
    } else {
      while (i < joined_.size() && joined_[i] != delim_) unquoted_ += joined_[i++];
    }
    spans.emplace_back(start, unquoted_.size() - start);
    if (i >= joined_.size()) break;
    ++i;  // the delimiter
    ++field_no;
    field_line = src_.line_number();
    if (i == joined_.size()) {  // trailing delimiter: one more empty field
      spans.emplace_back(unquoted_.size(), 0);
      break;
    }
  }
  fields_.clear();
  for (const auto& [off, len] : spans) fields_.emplace_back(unquoted_.data() + off, len);
  line_ = std::string_view(joined_).substr(0, joined_.find('\n'));
  return true;
}

}  // namespace twistfit::io
