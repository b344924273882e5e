#include "twistfit/common/format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// Dragonbox (Junekey Jeon, 2020) as shipped inside {fmt} (header-only here, so no shared
// library): the shortest decimal significand and exponent that round-trip, the closest one when
// several are shortest, ties to even: the digits std::to_chars(first, last, double) prints, at
// about a third of its cost in libstdc++ 12 (Ryu plus its own layout). The full table of powers
// of ten (~10 KiB) instead of the compressed one: a fifth faster per number. Its step for the
// common case is written out below (RegularDigits, over fmt's helpers and table); fmt's
// to_decimal does the rest (0, subnormals, powers of two).
#ifndef FMT_HEADER_ONLY  // (fmt::fmt-header-only defines it)
#define FMT_HEADER_ONLY
#endif
#define FMT_USE_FULL_CACHE_DRAGONBOX 1
#include <fmt/format.h>

#include "twistfit/common/exact_pow10.h"
#include "twistfit/common/format_lanes.h"

namespace twistfit {
namespace {

constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

constexpr std::uint64_t kPow10[] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull,
                                    100000000ull, 1000000000ull, 10000000000ull, 100000000000ull,
                                    1000000000000ull, 10000000000000ull, 100000000000000ull,
                                    1000000000000000ull, 10000000000000000ull, 100000000000000000ull,
                                    1000000000000000000ull, 10000000000000000000ull};

// "e-99" ... "e-01", "e+00" ... "e+99": the exponents of two digits, 4 bytes each.
constexpr struct Exponents {
  char text[199][4];
  constexpr Exponents() : text() {
    for (int e = -99; e <= 99; ++e) {
      const int ae = e < 0 ? -e : e;
      text[e + 99][0] = 'e';
      text[e + 99][1] = e < 0 ? '-' : '+';
      text[e + 99][2] = static_cast<char>('0' + ae / 10);
      text[e + 99][3] = static_cast<char>('0' + ae % 10);
    }
  }
} kExponents;

// Decimal digits of d >= 1: log10 from the bit length (1233/4096 ~ log10 2), then one compare.
int DigitCount(std::uint64_t d) {
  const int bits = 64 - __builtin_clzll(d);
  const int guess = (bits * 1233) >> 12;
  return guess + (d >= kPow10[guess]);
}

// Two numbers below 10^4 -> their 8 ASCII digits (hi first; little-endian: the first digit in the
// low byte) in one 64-bit word, all four
// pairs and all eight digits at once in 16-bit and 8-bit lanes (P. Khuong's method, as
// described by D. Lemire, "Converting integers to fix-digit representations quickly", 2021):
// x/100 = (x * 10486) >> 20 and y/10 = (y * 103) >> 10 are exact in these ranges.
std::uint64_t EightDigits(std::uint64_t hi, std::uint64_t lo) {
  const std::uint64_t merged = hi | (lo << 32);
  const std::uint64_t top = ((merged * 10486) >> 20) & ((std::uint64_t{0x7F} << 32) | 0x7F);
  const std::uint64_t bot = merged - 100 * top;
  const std::uint64_t hundreds = (bot << 16) + top;
  std::uint64_t tens = (hundreds * 103) >> 10;
  tens &= 0x000F000F000F000Full;
  tens += (hundreds - 10 * tens) << 8;
  return tens + 0x3030303030303030ull;
}
#if defined(__SSE2__)
using Digits16 = __m128i;
// hi, lo < 10^8 -> their 16 ASCII digits (hi's first) in one vector, both halves at once: each
// step splits every lane into quotient and remainder of a power of ten and interleaves them,
// 8-digit lanes -> 4 x 4 -> 8 x 2 -> 16 x 1 digits (the SSE2 form of W. Mula's method, as in
// "itoa" by Milo Yip's benchmark). The divisions are multiplications by reciprocals that are
// exact in these ranges: x/10^4 = (x * 0xd1b71759) >> 45 for x < 10^8, y/100 = (y * 5243) >> 19
// for y < 10^4, z/10 = (z * 6554) >> 16 for z < 100 (tests/common/test_format.cc compares the
// bytes with std::to_chars and asserts that every value of every 4-digit lane was among them).
Digits16 SixteenDigits(std::uint64_t hi, std::uint64_t lo) {
  const __m128i x = _mm_set_epi64x(static_cast<long long>(lo), static_cast<long long>(hi));
  // (hidden from the optimiser: GCC would turn the two multiplications by 100 and 10 into 10
  // shifts and adds, where one pmullw each is shorter and no slower)
  __m128i k100 = _mm_set1_epi16(100), k10 = _mm_set1_epi16(10);
  asm("" : "+x"(k100), "+x"(k10));
  const __m128i q4 = _mm_srli_epi64(_mm_mul_epu32(x, _mm_set1_epi32(static_cast<int>(0xd1b71759u))), 45);
  const __m128i r4 = _mm_sub_epi32(x, _mm_mul_epu32(q4, _mm_set1_epi32(10000)));
  const __m128i v4 = _mm_or_si128(q4, _mm_slli_epi64(r4, 32));  // 4 x 32-bit lanes < 10^4
  const __m128i q2 = _mm_srli_epi16(_mm_mulhi_epu16(v4, _mm_set1_epi16(5243)), 3);
  const __m128i r2 = _mm_sub_epi16(v4, _mm_mullo_epi16(q2, k100));
  const __m128i v2 = _mm_or_si128(q2, _mm_slli_epi32(r2, 16));  // 8 x 16-bit lanes < 100
  const __m128i q1 = _mm_mulhi_epu16(v2, _mm_set1_epi16(6554));
  const __m128i r1 = _mm_sub_epi16(v2, _mm_mullo_epi16(q1, k10));
  const __m128i v1 = _mm_or_si128(q1, _mm_slli_epi16(r1, 8));  // 16 bytes, one digit each
  return _mm_add_epi8(v1, _mm_set1_epi8('0'));
}
void Store16(char* p, Digits16 v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
Digits16 Load16(const char* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
// 1 + the digits of v up to its last one that is not '0' (v: the 16 after the first).
int SignificantDigits(Digits16 v) {
  const unsigned nonzero = ~static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_set1_epi8('0')))) & 0xFFFFu;
  return nonzero ? 33 - __builtin_clz(nonzero) : 1;
}
std::uint64_t Low8(Digits16 v) { return static_cast<std::uint64_t>(_mm_cvtsi128_si64(v)); }
std::uint64_t High8(Digits16 v) { return static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(v, v))); }
#else
struct Digits16 {
  std::uint64_t a, b;
};
Digits16 SixteenDigits(std::uint64_t hi, std::uint64_t lo) {
  return {EightDigits(hi / 10000, hi % 10000), EightDigits(lo / 10000, lo % 10000)};
}
void Store16(char* p, Digits16 v) {
  std::memcpy(p, &v.a, 8);
  std::memcpy(p + 8, &v.b, 8);
}
Digits16 Load16(const char* p) {
  Digits16 v;
  std::memcpy(&v.a, p, 8);
  std::memcpy(&v.b, p + 8, 8);
  return v;
}
std::uint64_t Low8(Digits16 v) { return v.a; }
int SignificantDigits(Digits16 v) {
  const std::uint64_t za = (v.a ^ 0x3030303030303030ull), zb = (v.b ^ 0x3030303030303030ull);
  if (zb) return 17 - __builtin_clzll(zb) / 8;
  return za ? 9 - __builtin_clzll(za) / 8 : 1;
}
std::uint64_t High8(Digits16 v) { return v.b; }
#endif

void Store8(char* p, std::uint64_t w) { std::memcpy(p, &w, 8); }

// "e-05", "e+17", "e-300" at `out`: the exponent of the scientific form.
char* Exponent(char* out, int e) {
  if (e > -100 && e < 100) {
    std::memcpy(out, kExponents.text[e + 99], 4);
    return out + 4;
  }
  const int ae = e < 0 ? -e : e;
  out[0] = 'e';
  out[1] = e < 0 ? '-' : '+';
  out[2] = static_cast<char>('0' + ae / 100);
  std::memcpy(out + 3, kPairs + (ae % 100) * 2, 2);
  return out + 5;
}

// std::to_chars' plain form: printf %f or %e style with the shortest digits, whichever is
// shorter, %f on a tie ([charconv.to.chars]). Value = digits x 10^q, 10^(m-1) <= digits < 10^m,
// m <= 17 (trailing zeros allowed: they are dropped here; the callers know m or count it). The
// digits are scaled to exactly 17 (digits x 10^(17-m): the significant ones first, then zeros),
// the first one apart and the other 16 in one register (SixteenDigits), whose last non-'0' byte
// gives the n significant digits; they are stored where the layout wants them in whole blocks:
// bytes may be written past the returned end (kFormatDoubleChars leaves room: those bytes are
// scratch).
// The choice, from the lengths n + 1 - e (%f below 1), n + 1 (%f with a point inside), e + 1
// (%f of an integer) against n + (n > 1) + 4 (%e with a two-digit exponent; a three-digit one
// only beyond 1e99 or below 1e-99, where %f is longer anyway):
//   e < 0:           %f when -e <= 3 + (n > 1)
//   0 <= e < n - 1:  %f always
//   e >= n - 1:      %f when e <= n + (n > 1) + 3
// Place: the layout itself, from the first digit c0, the 16 after it (v), the count n of
// significant digits and the exponent e (the lanes' copy computes those for 8 numbers at once).
[[gnu::always_inline]] inline char* Place(char* out, char c0, Digits16 v, int n, int e) {
  const int more = n > 1;
  if (e < 0) {
    if (-e <= 3 + more) {  // 0.000ddd
      Store8(out, 0x3030303030302E30ull);  // "0.000000"
      out += 1 - e;
      out[0] = c0;
      Store16(out + 1, v);
      return out + n;
    }
  } else if (e < n - 1) {  // the point after digit e + 1 (e <= 15): the digits, then the fraction again, shifted
    out[0] = c0;
    Store16(out + 1, v);
    out[e + 1] = '.';
    const std::uint64_t a = Low8(v), b = High8(v);
    const int j = 8 * e;  // bit offset of the fraction's first digit in (a, b)
    const std::uint64_t w0 = j == 0 ? a : j < 64 ? (a >> j) | (b << (64 - j)) : b >> (j - 64);
    const std::uint64_t w1 = j == 0 ? b : j < 64 ? b >> j : 0;
    Store8(out + e + 2, w0);
    Store8(out + e + 10, w1);
    return out + n + 1;
  } else if (e <= n + more + 3) {  // the digits and their zeros (e <= 15: only values below 2^53 get here)
    out[0] = c0;
    Store16(out + 1, v);
    return out + e + 1;
  }
  out[0] = c0;
  out[1] = '.';
  Store16(out + 2, v);
  out += n + more;  // "d" or "d.ddd"
  return Exponent(out, e);
}
char* Layout(char* out, std::uint64_t digits, int m, int q) {
  const std::uint64_t d17 = digits * kPow10[17 - m];
  // d17 = top x 10^8 + lo, top = first x 10^8 + hi; top < 10^9, so top / 10^8 =
  // (top x 1441151881) >> 57 (1441151881 = ceil(2^57 / 10^8), exact below 5.9e9)
  const std::uint64_t top = d17 / 100000000;
  const std::uint64_t first = (top * 1441151881) >> 57;
  const Digits16 v = SixteenDigits(top - first * 100000000, d17 - top * 100000000);
  return Place(out, static_cast<char>('0' + first), v, SignificantDigits(v), m + q - 1);  // (e: of the scientific form)
}

// A value of at most 8 significant digits (FormatDecimalTo's common case): digits x 10^q with
// 10^(m-1) <= digits < 10^m, m = 7 or 8 (trailing zeros allowed), laid out as Layout does but
// from one word of 8 ASCII digits (EightDigits) instead of the scaling to 17 and the vector.
char* Layout8(char* out, std::uint64_t digits, int m, int q) {
  const int e = m + q - 1;
  const std::uint64_t d8 = m == 8 ? digits : digits * 10;
  const std::uint64_t w = EightDigits(d8 / 10000, d8 % 10000);
  const int n = 8 - __builtin_clzll(w ^ 0x3030303030303030ull) / 8;  // the first digit is not '0'
  const int more = n > 1;
  if (e < 0) {
    if (-e <= 3 + more) {  // 0.000ddd
      Store8(out, 0x3030303030302E30ull);  // "0.000000"
      out += 1 - e;
      Store8(out, w);
      return out + n;
    }
  } else if (e < n - 1) {  // the point after digit e + 1 (e <= 6): the digits, then the fraction again, shifted
    Store8(out, w);
    out[e + 1] = '.';
    Store8(out + e + 2, w >> (8 * (e + 1)));
    return out + n + 1;
  } else if (e <= n + more + 3) {  // the digits and their zeros (e <= 12)
    Store8(out, w);
    Store8(out + 8, 0x3030303030303030ull);
    return out + e + 1;
  }
  out[0] = static_cast<char>(w);
  out[1] = '.';
  Store8(out + 2, w >> 8);
  out += n + more;
  return Exponent(out, e);
}

// Is a (> 0, finite) the double of a decimal of at most kDigits <= 15 significant digits? Then
// that decimal is the shortest that reads back as a: two different decimals of <= 15 digits are
// never the same double (DBL_DIG = 15), so no shorter one does, and the digits are those to_chars
// prints. The candidate: m = a x 10^j rounded, with j chosen so that m < 10^kDigits (m has
// kDigits or kDigits - 1 digits, trailing zeros included); it is that decimal when m x 10^-j, in
// one IEEE operation on exact operands (m < 2^53, |j| <= 22: Clinger's fast path, correctly
// rounded), gives a back. (A candidate off by one fails the check: the value is then left to
// Dragonbox, whose text is the same; a short decimal's candidate is within 0.22 of it.) Values read from files ("1004.64" uN.m / 10^6) pass; most computed
// values (17 digits) do not, and cost a multiplication and a division more.
// By the biased exponent of a: j = kDigits - ceil(e2 log10 2) (a < 2^e2; 1233/4096 ~ log10 2),
// 10^j for the candidate (rounded when j < 0: the check below proves the result), 10^|j| exact
// for the check, and q = -j; the exponents with |j| <= 22 only.
template <int kDigits>
struct DecimalScales {
  struct Entry {
    double scale, exact;
    int q;
  };
  static constexpr int J(int biased) { return kDigits - ((((biased - 1022) * 1233) + 4095) >> 12); }
  static constexpr int kFirst = [] { int b = 1; while (J(b) > 22) ++b; return b; }();
  static constexpr int kLast = [] { int b = 2046; while (J(b) < -22) --b; return b; }();
  Entry entry[kLast - kFirst + 1];
  constexpr DecimalScales() : entry() {
    for (int b = kFirst; b <= kLast; ++b) {
      const int j = J(b);
      entry[b - kFirst] = {j >= 0 ? kExactPow10[j] : 1 / kExactPow10[-j], kExactPow10[j >= 0 ? j : -j], -j};
    }
  }
};
template <int kDigits>
constexpr DecimalScales<kDigits> kDecimalScales;

template <int kDigits>
bool ShortDecimal(double a, std::uint64_t* digits, int* q) {
  using Scales = DecimalScales<kDigits>;
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  const unsigned i = static_cast<unsigned>(bits >> 52) - Scales::kFirst;  // (a normal: Regular)
  if (i > static_cast<unsigned>(Scales::kLast - Scales::kFirst)) return false;
  const auto& s = kDecimalScales<kDigits>.entry[i];
  const long long r = std::llrint(a * s.scale);
  if (r <= 0 || r >= static_cast<long long>(kPow10[kDigits])) return false;
  const double m = static_cast<double>(r);  // exact (r < 2^53); then one IEEE operation by an exact 10^|j|
  if ((s.q < 0 ? m / s.exact : m * s.exact) != a) return false;
  *digits = static_cast<std::uint64_t>(r);
  *q = s.q;
  return true;
}

// Sign, the special values, and what Layout cannot do; false: `a` (= |v| > 0, below 2^53) is
// left to the caller.
[[gnu::always_inline]] inline bool Special(char*& out, double v, double& a) {
  if (!std::isfinite(v)) {
    const std::string_view name = std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
    out = std::copy(name.begin(), name.end(), out);
    return true;
  }
  if (std::signbit(v)) *out++ = '-';
  a = std::fabs(v);
  if (a == 0) {
    *out++ = '0';
    return true;
  }
  // At and above 2^53 std::to_chars prints the exact integer where %f wins (a few values with
  // q > 0): leave those to it.
  if (a >= 9007199254740992.0) {
    out = std::to_chars(out, out + kFormatDoubleChars, a).ptr;
    return true;
  }
  return false;
}

namespace dbx = fmt::detail::dragonbox;

// Dragonbox's shortest digits (round to nearest, ties to even) of a normal double whose
// significand bits are not all zero (`bits`, sign cleared): fmt's to_decimal<double>
// (format-inl.h, whose helpers and table of powers of ten it calls) step for step, with kappa =
// 2, but without its removal of trailing zeros (Layout drops them from the digit vector, and
// takes digits < 10^17). Value = digits x 10^q.
struct DecimalDigits {
  std::uint64_t digits;
  int q;
};
[[gnu::always_inline]] inline DecimalDigits RegularDigits(std::uint64_t bits) {
  using cache = dbx::cache_accessor<double>;
  const int exponent = static_cast<int>(bits >> 52) - 1075;
  const std::uint64_t significand = (bits & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1} << 52);
  const bool even = (significand & 1) == 0;  // the interval's endpoints belong to it
  const int minus_k = dbx::floor_log10_pow2(exponent) - 2;
  const auto power = cache::get_cached_power(-minus_k);
  const int beta = exponent + dbx::floor_log2_pow10(-minus_k);
  const std::uint32_t deltai = cache::compute_delta(power, beta);
  const std::uint64_t two_fc = significand << 1;
  const auto z = cache::compute_mul((two_fc | 1) << beta, power);
  std::uint64_t s = dbx::divide_by_10_to_kappa_plus_1(z.result);  // the larger divisor, 10^3
  std::uint32_t r = static_cast<std::uint32_t>(z.result - 1000 * s);
  if (r < deltai) {
    if (!(r == 0 && z.is_integer && !even)) return {s, minus_k + 3};
    --s;  // the right endpoint excluded
    r = 1000;
  } else if (r == deltai) {
    const auto x = cache::compute_mul_parity(two_fc - 1, power, beta);
    if (x.parity || (x.is_integer && even)) return {s, minus_k + 3};
  }
  std::uint32_t dist = r - (deltai / 2) + 50;  // the smaller divisor, 10^2
  const bool approx_y_parity = ((dist ^ 50) & 1) != 0;
  const bool divisible = dbx::check_divisibility_and_divide_by_pow10<2>(dist);
  s = s * 10 + dist;
  if (divisible) {
    const auto y = cache::compute_mul_parity(two_fc, power, beta);
    if (y.parity != approx_y_parity || (y.is_integer && (s & 1))) --s;  // ties to even
  }
  return {s, minus_k + 2};
}

// Is v (bits) a normal double of magnitude below 2^53 whose significand bits are not all zero:
// one test for everything RegularDigits and Layout take. Else (0, subnormals, powers of two,
// >= 2^53, inf, nan) Special and fmt's own to_decimal do it.
[[gnu::always_inline]] inline bool Regular(std::uint64_t bits) {
  const std::uint64_t mag = bits & ~(std::uint64_t{1} << 63);  // biased exponent 1 ... 1075 (below 2^53):
  return mag - (std::uint64_t{1} << 52) < (std::uint64_t{1076} << 52) - (std::uint64_t{1} << 52) &&
         (mag & ((std::uint64_t{1} << 52) - 1)) != 0;
}

[[gnu::noinline]] char* Irregular(char* out, double v) {
  double a;
  if (Special(out, v, a)) return out;
  const auto d = dbx::to_decimal(a);
  return Layout(out, d.significand, DigitCount(d.significand), d.exponent);
}

// The shortest text of v (Dragonbox's digits, laid out as to_chars does), in line. kDecimal: a
// decimal of at most 8, then 15 digits is found first without Dragonbox (the same text).
template <bool kDecimal>
[[gnu::always_inline]] inline char* Shortest(char* out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  if (!Regular(bits)) [[unlikely]]
    return Irregular(out, v);
  *out = '-';
  out += bits >> 63;
  if constexpr (kDecimal) {
    std::uint64_t digits;
    int q;
    const double a = std::fabs(v);
    if (ShortDecimal<8>(a, &digits, &q)) return Layout8(out, digits, digits >= 10000000 ? 8 : 7, q);
    if (ShortDecimal<15>(a, &digits, &q)) return Layout(out, digits, digits >= 100000000000000ull ? 15 : 14, q);
  }
  const DecimalDigits d = RegularDigits(bits & ~(std::uint64_t{1} << 63));
  // (RegularDigits' digits have 15 to 17 digits: 4.5e14 ... 8.9e16 over every binade, the
  // smallest and largest significands and 20000 random ones each, checked by hand)
  return Layout(out, d.digits, 15 + (d.digits >= 1000000000000000ull) + (d.digits >= 10000000000000000ull), d.q);
}

// Cell i of a row: the row before's text when the bits are the same, else format(out, v), kept.
template <class Format>
[[gnu::always_inline]] inline char* Remembered(char* out, double v, RowMemo& memo, std::size_t i, Format format) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  if (bits == memo.bits[i]) {
    std::memcpy(out, memo.text[i], sizeof memo.text[i]);
    return out + memo.len[i];
  }
  char* const end = format(out, v);
  std::memcpy(memo.text[i], out, sizeof memo.text[i]);  // (bytes past `end` are scratch)
  memo.bits[i] = bits;
  memo.len[i] = static_cast<std::uint32_t>(end - out);
  return end;
}

}  // namespace

// (flatten: Dragonbox inlined here, no call and no register saves per number)
[[gnu::flatten]] char* FormatDecimalTo(char* out, double v) { return Shortest<true>(out, v); }
[[gnu::flatten]] char* FormatDoubleTo(char* out, double v) { return Shortest<false>(out, v); }

bool FormatCopyAvailable(FormatCopy copy) {
  return copy == FormatCopy::kLanes512   ? format_lanes::LaneDigitsAvailable()
         : copy == FormatCopy::kLanes256 ? format_lanes::LaneDigits256Available()
                                         : true;
}

namespace {
// The copy that runs: kBest resolved by cpuid (once per process).
FormatCopy Resolved(FormatCopy copy) {
  static const FormatCopy best = format_lanes::LaneDigitsAvailable()      ? FormatCopy::kLanes512
                                 : format_lanes::LaneDigits256Available() ? FormatCopy::kLanes256
                                                                          : FormatCopy::kPortable;
  return copy == FormatCopy::kBest ? best : copy;
}
unsigned LaneDigits(FormatCopy copy, const double* v, std::size_t n, format_lanes::Digits8* d) {
  return copy == FormatCopy::kLanes512 ? format_lanes::LaneDigits(v, n, d) : format_lanes::LaneDigits256(v, n, d);
}

// Cell x from lane i of the lanes' digits (format_lanes.h): its layout (Place); a lane the vector
// could not settle is formatted by the scalar code, out of line.
[[gnu::always_inline]] inline char* LaneCell(char* o, double x, const format_lanes::Digits8& d, unsigned done,
                                             std::size_t i) {
  if (!(done >> i & 1)) [[unlikely]]
    return FormatDoubleTo(o, x);
  *o = '-';
  o += std::signbit(x);
  return Place(o, static_cast<char>('0' + d.first[i]), Load16(d.rest[i]), static_cast<int>(d.n[i]),
               static_cast<int>(d.e[i]));
}

// The lanes' copy of FormatCellsTo: the digits of the row's numbers (all n, repeats included: the
// lanes cost the same) from one AVX-512 pass, in ASCII, then each cell's layout.
[[gnu::always_inline]] inline char* CellsByLanes(char* out, const double* v, std::size_t n, RowMemo& memo,
                                                 FormatCopy copy) {
  format_lanes::Digits8 d;
  const unsigned done = LaneDigits(copy, v, n, &d);
  for (std::size_t i = 0; i < n; ++i) {
    if (i) *out++ = ',';
    out = Remembered(out, v[i], memo, i, [&d, done, i](char* o, double x) { return LaneCell(o, x, d, done, i); });
  }
  return out;
}

[[gnu::always_inline]] inline char* CellsPortable(char* out, const double* v, std::size_t n, RowMemo& memo) {
  for (std::size_t i = 0; i < n; ++i) {
    if (i) *out++ = ',';
    out = Remembered(out, v[i], memo, i, [](char* o, double x) { return Shortest<false>(o, x); });
  }
  return out;
}
}  // namespace

// (one call a row: the register saves once, not once a number)
[[gnu::flatten]] char* FormatCellsTo(char* out, const double* v, std::size_t n, RowMemo& memo) {
  const FormatCopy copy = Resolved(memo.copy);
  if (n <= RowMemo::kCells && copy != FormatCopy::kPortable) return CellsByLanes(out, v, n, memo, copy);
  return CellsPortable(out, v, n, memo);
}

namespace {
// A block's rows, cell(out, x, j, r) formatting cell j of row r where its bits do not repeat.
// Remembered's memo, but its texts are taken from the output at the block's end, not after each
// cell: reading a text back right after its many small stores cannot be forwarded from them and
// waits for them (half the time of this loop in predict, by perf). Within the block a repeat is
// copied from the column's last text in the output (memmove: for one short cell a row that text
// ends fewer than 32 bytes before `out`), or from the memo before the column's first write.
template <class Cell>
[[gnu::always_inline]] inline char* BlockRows(char* out, const double* block, std::size_t rows, std::size_t n,
                                              RowMemo& memo, Cell cell) {
  constexpr std::size_t kRows = RowMemo::kBlockRows;
  const char* text[RowMemo::kCells];
  for (std::size_t j = 0; j < n; ++j) text[j] = memo.text[j];
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j) *out++ = ',';
      const double x = block[j * kRows + r];
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      if (bits == memo.bits[j]) {
        std::memmove(out, text[j], sizeof memo.text[j]);
        out += memo.len[j];
        continue;
      }
      char* const end = cell(out, x, j, r);
      text[j] = out;
      memo.bits[j] = bits;
      memo.len[j] = static_cast<std::uint32_t>(end - out);
      out = end;
    }
    *out++ = '\n';
  }
  for (std::size_t j = 0; j < n; ++j)  // (bytes past a text are scratch, inside the caller's room)
    if (text[j] != memo.text[j]) std::memcpy(memo.text[j], text[j], sizeof memo.text[j]);
  return out;
}
}  // namespace

// The lanes' copy takes a column of the block (its rows' values of one cell: predict's grid makes
// them neighbours, often of one binade) in one vector, and none for a column whose every value
// repeats the memo's (omega; a saturated torque): all its cells are copies.
[[gnu::flatten]] char* FormatRowBlockTo(char* out, const double* block, std::size_t rows, std::size_t n, RowMemo& memo) {
  constexpr std::size_t kRows = RowMemo::kBlockRows;
  const FormatCopy copy = Resolved(memo.copy);
  if (copy == FormatCopy::kPortable)
    return BlockRows(out, block, rows, n, memo, [](char* o, double x, std::size_t, std::size_t) { return Shortest<false>(o, x); });
  format_lanes::Digits8 d[RowMemo::kCells];
  unsigned done[RowMemo::kCells];
  for (std::size_t j = 0; j < n; ++j) {
    const double* column = block + j * kRows;
    bool repeats = true;
    for (std::size_t r = 0; r < rows; ++r) {
      std::uint64_t bits;
      std::memcpy(&bits, column + r, sizeof bits);
      repeats &= bits == memo.bits[j];
    }
    done[j] = repeats ? 0 : LaneDigits(copy, column, rows, &d[j]);
  }
  return BlockRows(out, block, rows, n, memo,
                   [&d, &done](char* o, double x, std::size_t j, std::size_t r) { return LaneCell(o, x, d[j], done[j], r); });
}

[[gnu::flatten]] char* FormatDecimalCellsTo(char* out, const double* v, std::size_t n, RowMemo& memo,
                                            unsigned computed) {
  if (computed == 0) {  // (the common case: a loop without the test)
    for (std::size_t i = 0; i < n; ++i) {
      *out++ = ',';
      out = Remembered(out, v[i], memo, i, [](char* o, double x) { return std::isnan(x) ? o : Shortest<true>(o, x); });
    }
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) {
    *out++ = ',';
    if (computed >> i & 1)
      out = Remembered(out, v[i], memo, i, [](char* o, double x) { return std::isnan(x) ? o : Shortest<false>(o, x); });
    else
      out = Remembered(out, v[i], memo, i, [](char* o, double x) { return std::isnan(x) ? o : Shortest<true>(o, x); });
  }
  return out;
}

std::string FormatDouble(double v) {
  char buf[kFormatDoubleChars];
  return std::string(buf, FormatDoubleTo(buf, v));
}

std::string FormatHuman(double v) {
  if (!std::isfinite(v)) return FormatDouble(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  std::string s = buf;
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  // "e+09" -> "e9", "e-06" -> "e-6"
  std::string exp = s.substr(e + 1);
  const bool neg = exp[0] == '-';
  if (exp[0] == '+' || exp[0] == '-') exp.erase(0, 1);
  exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
  return s.substr(0, e + 1) + (neg ? "-" : "") + exp;
}

std::string FormatSignificant(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace twistfit
