// The common data row, read straight out of its line (StepBuilder::AddPlainRow, internal.h).
//
// Why: a TRIOS export is millions of rows like "1004.64\t1.000000e-03\t0.2\t0.005\t32768.00\t20.0367".
// Splitting each into a vector of views and parsing the cells through AddRow's general loop
// (field-count rules, missing cells, every error with its message) was most of `twistfit
// inspect`. Here the delimiters are found in blocks in the line as it lies in the file, and only
// the used cells parsed, with whole-word loads (safe: the line is followed by kLinePad readable
// bytes) and no per-cell rule checks. A row that needs any rule (another field count, a missing,
// odd or bad cell, a long line) is handed back untouched and AddRow decides it, so every message
// and rule stays AddRow's, and the values are the same bits (the same ScanDecimal, the same
// scaling). (A copy of the line into a zero-padded buffer was tried first: the word loads that
// straddle the copy's stores cannot be forwarded, and it ran 8 % slower than AddRow itself.)
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "twistfit/io/internal.h"
#include "twistfit/io/number_scan.h"

namespace twistfit::io {

namespace internal {

std::size_t FieldEndsPortable(const char* buf, std::size_t n, char delim, std::uint16_t* ends) {
  // (little-endian words, as CellWord: byte i of the block is byte i of the word)
  constexpr std::uint64_t kLow7 = 0x7F7F7F7F7F7F7F7Full;
  const std::uint64_t d = 0x0101010101010101ull * static_cast<unsigned char>(delim);
  std::size_t k = 0;
  for (std::size_t at = 0; at < n; at += 8) {
    std::uint64_t w;
    std::memcpy(&w, buf + at, 8);
    const std::uint64_t x = w ^ d;  // delimiter bytes -> 0
    // The high bit of exactly the zero bytes of x (no borrow between bytes, unlike x - 0x01..).
    std::uint64_t z = ~(((x & kLow7) + kLow7) | x | kLow7);
    if (n - at < 8) z &= (std::uint64_t{1} << (8 * (n - at))) - 1;  // the bytes past the line
    for (; z != 0; z &= z - 1) ends[k++] = static_cast<std::uint16_t>(at + static_cast<std::size_t>(__builtin_ctzll(z)) / 8);
  }
  return k;
}

#if defined(__SSE2__)
std::size_t FieldEndsSse2(const char* buf, std::size_t n, char delim, std::uint16_t* ends) {
  const __m128i d = _mm_set1_epi8(delim);
  std::size_t k = 0;
  for (std::size_t at = 0; at < n; at += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(buf + at));
    auto m = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, d)));
    if (n - at < 16) m &= (1u << (n - at)) - 1;  // the bytes past the line
    for (; m != 0; m &= m - 1) ends[k++] = static_cast<std::uint16_t>(at + static_cast<unsigned>(__builtin_ctz(m)));
  }
  return k;
}
#endif

}  // namespace internal

bool StepBuilder::AddPlainRow(std::string_view line, char delim) {
  const std::size_t n = line.size();
  // (not the first two rows: AddRow reserves the channels from the second's length, columns.cc)
  if (n > kPlainRowBytes || step_.rows < 2 || nused_ == 0 || ctx_.decimal == ',') return false;
  if (static_cast<unsigned>(delim - '0') < 10) return false;  // (a cell must end at a non-digit)
  const char* const buf = line.data();
  // bounds[0] = -1 (as uint16), then the delimiters, then n: field f is (bounds[f], bounds[f + 1]).
  std::uint16_t bounds[kPlainRowBytes + 2];
  bounds[0] = 0xFFFF;
  const std::size_t delims = internal::FieldEnds(buf, n, delim, bounds + 1);
  if (delims + 1 != nfields_) return false;
  bounds[delims + 1] = static_cast<std::uint16_t>(n);
  double values[kNumQuantities];
  for (int u = 0; u < nused_; ++u) {
    const int q = used_q_[u];
    const int f = used_field_[q];
    // Each cell ends at a delimiter or at the line's terminator, and 17 bytes from its start are
    // readable (kLinePad): ScanDecimal's padded form.
    const char* const cell = buf + static_cast<std::uint16_t>(bounds[f] + 1);
    const char* const end = buf + bounds[f + 1];
    double v;
    if (!internal::ScanShortDecimal(cell, end, &v) && !internal::ScanDecimal<true>(cell, end, &v)) return false;
    const double x = divisor_[q] != 0 ? v / divisor_[q] : v * scale_[q];  // (AddRow's kOk)
    // The range takes the value at once: if a later cell hands the row back, AddRow parses
    // this cell to the same value (ScanDecimal's contract) and extends the range by it again,
    // which changes nothing, before it keeps the row or stops the read.
    ChannelRange& r = step_.range[q];
    if (!(x >= r.min)) r.min = x;
    if (!(x <= r.max)) r.max = x;
    values[q] = x;
  }
  if (keep_)
    for (int u = 0; u < nused_; ++u) channel_[used_q_[u]]->push_back(values[used_q_[u]]);
  ++step_.rows;
  if (stream_ && ++buffered_ >= kChunkRows) Emit(false);
  return true;
}

}  // namespace twistfit::io
