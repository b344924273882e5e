#include "twistfit/common/format_lanes.h"
#include "twistfit/common/cpu.h"

#ifndef FMT_HEADER_ONLY  // (fmt::fmt-header-only defines it)
#define FMT_HEADER_ONLY
#endif
#define FMT_USE_FULL_CACHE_DRAGONBOX 1  // (as in format.cc: the same table, the same inline functions)
#include <fmt/format.h>

// TWISTFIT_FORMAT_NO_LANES: built as for a CPU other than x86-64 (the #else at the end: no lanes),
// for the suite's portable object of format.cc (tests/common/CMakeLists.txt).
#if defined(__x86_64__) && !defined(TWISTFIT_FORMAT_NO_LANES)
// (GCC 12's avx512fintrin.h makes its "undefined" vectors by self-initialisation, which
// -Wuninitialized reports at every intrinsic that uses one: a false positive)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#define TWISTFIT_FORMAT_LANES 1
#endif

namespace twistfit::format_lanes {
#ifdef TWISTFIT_FORMAT_LANES
#define TWISTFIT_AVX512 __attribute__((target("avx512f,avx512dq,avx512bw,avx512cd")))
namespace {

namespace dbx = fmt::detail::dragonbox;

// fmt's 128-bit significands of 10^k (k = min_k ... max_k), high word first, as one array that a
// gather can index (fmt keeps its table inside a function): 10^k = g x 2^(floor(log2 10^k) - 127),
// |error| < 1 unit of g.
struct Pow10Table {
  static constexpr int kMinK = dbx::float_info<double>::min_k, kMaxK = dbx::float_info<double>::max_k;
  std::uint64_t word[2 * (kMaxK - kMinK + 1)];
};
const Pow10Table& Powers() {
  static const Pow10Table table = [] {
    Pow10Table t{};
    for (int k = Pow10Table::kMinK; k <= Pow10Table::kMaxK; ++k) {
      const auto g = dbx::cache_accessor<double>::get_cached_power(k);
      t.word[2 * (k - Pow10Table::kMinK)] = g.high();
      t.word[2 * (k - Pow10Table::kMinK) + 1] = g.low();
    }
    return t;
  }();
  return table;
}

// Two steps written once for both widths (P: the intrinsics' prefix, _mm512 or _mm256; V: the
// vector type; S: the suffix of the whole-register operations, si512 or si256; SET64: the 64-bit
// broadcast; NAME, ATTR: the function and its target).
// MulHigh: the high 64 bits of a x b (unsigned, per lane) from four 32 x 32-bit products; *lo: the
// low 64.
#define TWISTFIT_MUL_HIGH(NAME, ATTR, P, V, S, SET64)                                                   \
  ATTR inline V NAME(V a, V b, V* lo) {                                                                 \
    const V m32 = SET64(0xFFFFFFFF);                                                                    \
    const V ah = P##_srli_epi64(a, 32), bh = P##_srli_epi64(b, 32);                                     \
    const V p00 = P##_mul_epu32(a, b), p01 = P##_mul_epu32(a, bh);                                      \
    const V p10 = P##_mul_epu32(ah, b), p11 = P##_mul_epu32(ah, bh);                                    \
    const V mid = P##_add_epi64(P##_add_epi64(P##_srli_epi64(p00, 32), P##_and_##S(p01, m32)),          \
                                P##_and_##S(p10, m32));                                                 \
    if (lo) *lo = P##_or_##S(P##_slli_epi64(mid, 32), P##_and_##S(p00, m32));                           \
    return P##_add_epi64(P##_add_epi64(p11, P##_srli_epi64(p01, 32)),                                   \
                         P##_add_epi64(P##_srli_epi64(p10, 32), P##_srli_epi64(mid, 32)));              \
  }
// EightAscii: x < 10^8 in each 64-bit lane -> its 8 ASCII digits, the first in the lowest byte:
// format.cc's SixteenDigits (W. Mula's method: 8-digit lanes -> 4 x 4 -> 8 x 2 -> 8 x 1 digits by
// reciprocals exact in these ranges: x/10^4 = (x * 0xd1b71759) >> 45, y/100 = (y * 5243) >> 19,
// z/10 = (z * 6554) >> 16) on every lane. (k100 and k10 are hidden from the optimiser, which would
// make the multiplications by 100 and 10 shifts and adds.)
#define TWISTFIT_EIGHT_ASCII(NAME, ATTR, P, V, S, SET64)                                                \
  ATTR inline V NAME(V x) {                                                                             \
    const V q4 = P##_srli_epi64(P##_mul_epu32(x, SET64(0xd1b71759)), 45);                               \
    const V r4 = P##_sub_epi32(x, P##_mul_epu32(q4, SET64(10000)));                                     \
    const V v4 = P##_or_##S(q4, P##_slli_epi64(r4, 32));                                                \
    V k100 = P##_set1_epi16(100), k10 = P##_set1_epi16(10);                                             \
    asm("" : "+v"(k100), "+v"(k10));                                                                    \
    const V q2 = P##_srli_epi16(P##_mulhi_epu16(v4, P##_set1_epi16(5243)), 3);                          \
    const V r2 = P##_sub_epi16(v4, P##_mullo_epi16(q2, k100));                                          \
    const V v2 = P##_or_##S(q2, P##_slli_epi32(r2, 16));                                                \
    const V q1 = P##_mulhi_epu16(v2, P##_set1_epi16(6554));                                             \
    const V r1 = P##_sub_epi16(v2, P##_mullo_epi16(q1, k10));                                           \
    return P##_add_epi8(P##_or_##S(q1, P##_slli_epi16(r1, 8)), P##_set1_epi8('0'));                    \
  }
TWISTFIT_MUL_HIGH(MulHigh, TWISTFIT_AVX512, _mm512, __m512i, si512, _mm512_set1_epi64)
TWISTFIT_EIGHT_ASCII(EightAscii, TWISTFIT_AVX512, _mm512, __m512i, si512, _mm512_set1_epi64)

// The digits (m = 15, 16, 17 of them, value = digits x 10^q) laid out as format.cc's Layout does:
// scaled to 17 digits, split into the first, the next 8 and the last 8, those in ASCII, the count
// of significant ones from the trailing '0' bytes, e = m + q - 1.
TWISTFIT_AVX512 inline void Ascii(__m512i digits, __m512i m, __m512i q, Digits8* out) {
  const __m512i scale = _mm512_permutexvar_epi64(_mm512_sub_epi64(m, _mm512_set1_epi64(15)),
                                                 _mm512_set_epi64(1, 1, 1, 1, 1, 1, 10, 100));  // 10^(17 - m)
  const __m512i d17 = _mm512_mullo_epi64(digits, scale);
  // top = d17 / 10^8 = (d17 x ceil(2^90 / 10^8)) >> 90 (exact for every 64-bit d17); first = top /
  // 10^8 = (top x 1441151881) >> 57 (top < 10^9; exact below 5.9e9)
  const __m512i e8 = _mm512_set1_epi64(100000000);
  const __m512i top = _mm512_srli_epi64(MulHigh(d17, _mm512_set1_epi64(static_cast<long long>(0xABCC77118461CEFDull)), nullptr), 26);
  const __m512i lo = _mm512_sub_epi64(d17, _mm512_mul_epu32(top, e8));
  const __m512i first = _mm512_srli_epi64(_mm512_mul_epu32(top, _mm512_set1_epi64(1441151881)), 57);
  const __m512i hi = _mm512_sub_epi64(top, _mm512_mul_epu32(first, e8));
  const __m512i a = EightAscii(hi), b = EightAscii(lo);
  // n = 17 - (leading '0' bytes of b, from its top) / 8 ... or 9 - those of a when b is all '0'
  // (lzcnt of 0 is 64: a all '0' gives n = 1)
  const __m512i zeros = _mm512_set1_epi8('0');
  const __m512i za = _mm512_xor_si512(a, zeros), zb = _mm512_xor_si512(b, zeros);
  const __m512i na = _mm512_sub_epi64(_mm512_set1_epi64(9), _mm512_srli_epi64(_mm512_lzcnt_epi64(za), 3));
  const __m512i nb = _mm512_sub_epi64(_mm512_set1_epi64(17), _mm512_srli_epi64(_mm512_lzcnt_epi64(zb), 3));
  _mm512_storeu_si512(out->n, _mm512_mask_blend_epi64(_mm512_test_epi64_mask(zb, zb), na, nb));
  _mm512_storeu_si512(out->first, first);
  _mm512_storeu_si512(out->e, _mm512_add_epi64(m, _mm512_sub_epi64(q, _mm512_set1_epi64(1))));
  // number i's 16 bytes: a[i] then b[i]
  _mm512_storeu_si512(out->rest[0], _mm512_permutex2var_epi64(a, _mm512_set_epi64(11, 3, 10, 2, 9, 1, 8, 0), b));
  _mm512_storeu_si512(out->rest[4], _mm512_permutex2var_epi64(a, _mm512_set_epi64(15, 7, 14, 6, 13, 5, 12, 4), b));
}

}  // namespace

// v = c x 2^e2 (c: 53 bits with the hidden one, e2 = biased - 1075 <= 0), its rounding interval
// v +- 2^(e2-1) (not a power of two: symmetric). At the scale 10^k, k = floor(e2 log10 2),
// X = v / 10^k lies in [2^52, 2^53 x 10) and the interval [X - H, X + H] is 1 <= 2H < 10 wide, so
// it holds at most one multiple of 10: if it does, that is the shortest (Layout drops the zeros);
// else every integer in it has X's length and the shortest is the integer nearest X. Computed at
// the scale 10^(k+1) (Y = X / 10: the multiple is 10 floor(Y + H/10), inside when the fraction of
// Y + H/10 is below 2H/10; the nearest integer is 10 floor(Y) + round(10 frac(Y))), from the
// 128-bit g of 10^-(k+1): Y's fraction, H/10 and 2H/10 in 4.60 fixed point, each within 2 units of
// the truth. A decision those values cannot make with a margin of 4 units (10 x that for X's half)
// leaves the lane to the scalar code. Every step below is that of the scalar form, lane by lane.
TWISTFIT_AVX512 unsigned LaneDigits(const double* v, std::size_t n, Digits8* out) {
  constexpr std::uint64_t kOne = std::uint64_t{1} << 60, kMargin = 4, kFracMask = (std::uint64_t{1} << 52) - 1;
  // (first: the table's guard and its possible call come before any vector is live, so none is
  // spilled around them)
  const long long* table = reinterpret_cast<const long long*>(Powers().word);
  const __mmask8 live = static_cast<__mmask8>((1u << n) - 1);
  const __m512i bits = _mm512_maskz_loadu_epi64(live, v);
  const __m512i mag = _mm512_and_si512(bits, _mm512_set1_epi64(0x7FFFFFFFFFFFFFFF));
  const __m512i frac = _mm512_and_si512(mag, _mm512_set1_epi64(kFracMask));
  // Regular: biased exponent 1 ... 1075 and significand bits not all zero (format.cc Regular)
  const __mmask8 regular =
      _mm512_mask_cmplt_epu64_mask(_mm512_test_epi64_mask(frac, frac), _mm512_sub_epi64(mag, _mm512_set1_epi64(kFracMask + 1)),
                                   _mm512_set1_epi64((std::uint64_t{1076} << 52) - (std::uint64_t{1} << 52))) & live;
  const __m512i c = _mm512_or_si512(frac, _mm512_set1_epi64(kFracMask + 1));
  const __m512i e2 = _mm512_sub_epi64(_mm512_srli_epi64(mag, 52), _mm512_set1_epi64(1075));
  // k = floor(e2 log10 2), beta = e2 + floor(log2 10^-(k+1)) (-4 ... 0): fmt's approximations
  // (floor_log10_pow2, floor_log2_pow10), exact over these exponents; products below 2^31
  const __m512i k = _mm512_srai_epi64(_mm512_mul_epi32(e2, _mm512_set1_epi64(315653)), 20);
  const __m512i nk1 = _mm512_sub_epi64(_mm512_set1_epi64(-1), k);  // -(k+1), -1 ... 323
  const __m512i beta = _mm512_add_epi64(e2, _mm512_srai_epi64(_mm512_mul_epi32(nk1, _mm512_set1_epi64(1741647)), 19));
  const __m512i index = _mm512_slli_epi64(_mm512_sub_epi64(nk1, _mm512_set1_epi64(Pow10Table::kMinK)), 1);
  const __m512i zero = _mm512_setzero_si512();
  // One power for every lane when the regular lanes share lane 0's exponent's power (a column of
  // predict's grid: neighbours, mostly of one binade): two loads and broadcasts instead of the
  // gathers, whose latency is most of this function's wait.
  __m512i gh, gl;
  const __m512i index0 = _mm512_permutexvar_epi64(zero, index);
  if ((regular & 1) && _mm512_mask_cmpneq_epi64_mask(regular, index, index0) == 0) {
    const long long i0 = _mm_cvtsi128_si64(_mm512_castsi512_si128(index));
    gh = _mm512_set1_epi64(table[i0]);
    gl = _mm512_set1_epi64(table[i0 + 1]);
  } else {
    gh = _mm512_mask_i64gather_epi64(zero, regular, index, table, 8);
    gl = _mm512_mask_i64gather_epi64(zero, regular, index, table + 1, 8);
  }
  // cs = c 2^(11 + beta) < 2^64; p = cs x g / 2^64 = Y x 2^74: Y's integer part over 10 fraction
  // bits in the high word, the fraction in 4.60 from both words
  const __m512i cs = _mm512_sllv_epi64(c, _mm512_add_epi64(beta, _mm512_set1_epi64(11)));
  __m512i p_lo;
  __m512i p_hi = MulHigh(cs, gh, &p_lo);
  const __m512i cross = MulHigh(cs, gl, nullptr);
  const __m512i sum = _mm512_add_epi64(p_lo, cross);
  p_hi = _mm512_mask_add_epi64(p_hi, _mm512_cmplt_epu64_mask(sum, p_lo), p_hi, _mm512_set1_epi64(1));  // the carry
  p_lo = sum;
  const __m512i int_y = _mm512_srli_epi64(p_hi, 10);
  const __m512i frac_y = _mm512_or_si512(_mm512_slli_epi64(_mm512_and_si512(p_hi, _mm512_set1_epi64(1023)), 50),
                                         _mm512_srli_epi64(p_lo, 14));
  // 2H/10 x 2^60 = g 2^(beta - 127 + 60) = gh >> (3 - beta); H/10 one bit less
  const __m512i width = _mm512_srlv_epi64(gh, _mm512_sub_epi64(_mm512_set1_epi64(3), beta));
  const __m512i upper = _mm512_add_epi64(frac_y, _mm512_srli_epi64(width, 1));  // Y + H/10 - int_y (< 1.5)
  const __m512i dist = _mm512_and_si512(upper, _mm512_set1_epi64(kOne - 1));       // (X + H - t) / 10
  const __m512i x10 = _mm512_mullo_epi64(frac_y, _mm512_set1_epi64(10));           // X's last digit, fraction
  const __m512i x10_frac = _mm512_and_si512(x10, _mm512_set1_epi64(kOne - 1));
  // undecided: t at an end of the interval, D at 2H, X at a half (within the margins)
  const __mmask8 near_end = _mm512_cmpgt_epu64_mask(_mm512_sub_epi64(dist, _mm512_set1_epi64(kMargin)),
                                                    _mm512_set1_epi64(kOne - 2 * kMargin));
  const __mmask8 near_width =
      _mm512_cmple_epu64_mask(_mm512_sub_epi64(dist, _mm512_sub_epi64(width, _mm512_set1_epi64(kMargin))),
                              _mm512_set1_epi64(2 * kMargin));
  const __mmask8 tie = _mm512_cmple_epu64_mask(_mm512_sub_epi64(x10_frac, _mm512_set1_epi64(kOne / 2 - 10 * kMargin)),
                                               _mm512_set1_epi64(20 * kMargin));
  const __mmask8 done = regular & ~(near_end | near_width | tie);
  const __mmask8 inside = _mm512_cmplt_epu64_mask(dist, width);  // t = 10 tens inside the interval
  const __m512i tens = _mm512_add_epi64(int_y, _mm512_srli_epi64(upper, 60));
  const __m512i nearest = _mm512_add_epi64(
      _mm512_mullo_epi64(int_y, _mm512_set1_epi64(10)),
      _mm512_add_epi64(_mm512_srli_epi64(x10, 60), _mm512_and_si512(_mm512_srli_epi64(x10, 59), _mm512_set1_epi64(1))));
  const __m512i digits = _mm512_mask_blend_epi64(inside, nearest, tens);
  const __m512i one = _mm512_set1_epi64(1);
  const __m512i q = _mm512_mask_blend_epi64(inside, k, _mm512_add_epi64(k, one));
  const __mmask8 long_tens = _mm512_cmpge_epu64_mask(tens, _mm512_set1_epi64(1000000000000000));
  const __mmask8 long_nearest = _mm512_cmpge_epu64_mask(nearest, _mm512_set1_epi64(10000000000000000));
  const __m512i m_tens = _mm512_mask_add_epi64(_mm512_set1_epi64(15), long_tens, _mm512_set1_epi64(15), one);
  const __m512i m_nearest = _mm512_mask_add_epi64(_mm512_set1_epi64(16), long_nearest, _mm512_set1_epi64(16), one);
  Ascii(digits, _mm512_mask_blend_epi64(inside, m_nearest, m_tens), q, out);
  return done;
}

// The AVX2 copy: the same steps on 4 lanes of a ymm (two calls for 8 numbers). AVX2 has no
// unsigned 64-bit compare (signed compares of values with the sign bit flipped), no 64-bit
// multiplication by a constant (shifts and adds for x10 and x100), no 64-bit arithmetic shift (the
// products for k and beta fit 32 bits: a 32-bit shift of each half gives the sign-extended 64-bit
// result) and no lzcnt (the count of significant digits from a byte mask, per lane).
#define TWISTFIT_AVX2 __attribute__((target("avx2")))
namespace {

TWISTFIT_MUL_HIGH(MulHigh4, TWISTFIT_AVX2, _mm256, __m256i, si256, _mm256_set1_epi64x)
TWISTFIT_AVX2 inline __m256i GreaterU(__m256i a, __m256i b) {  // a > b unsigned: all ones per lane
  const __m256i flip = _mm256_set1_epi64x(static_cast<long long>(0x8000000000000000ull));
  return _mm256_cmpgt_epi64(_mm256_xor_si256(a, flip), _mm256_xor_si256(b, flip));
}
TWISTFIT_AVX2 inline __m256i Set(std::uint64_t x) { return _mm256_set1_epi64x(static_cast<long long>(x)); }
TWISTFIT_AVX2 inline __m256i Times10(__m256i x) {
  return _mm256_add_epi64(_mm256_slli_epi64(x, 3), _mm256_slli_epi64(x, 1));
}
TWISTFIT_EIGHT_ASCII(EightAscii4, TWISTFIT_AVX2, _mm256, __m256i, si256, _mm256_set1_epi64x)

// Lanes at..at+3 of out from v[0 .. n-1] (n <= 4); returns their done bits (bit i: v[i]).
TWISTFIT_AVX2 unsigned Lanes4(const double* v, std::size_t n, Digits8* out, std::size_t at) {
  constexpr std::uint64_t kOne = std::uint64_t{1} << 60, kMargin = 4, kFracMask = (std::uint64_t{1} << 52) - 1;
  const long long* table = reinterpret_cast<const long long*>(Powers().word);
  const __m256i live = _mm256_cmpgt_epi64(Set(n), _mm256_set_epi64x(3, 2, 1, 0));
  const __m256i bits = _mm256_maskload_epi64(reinterpret_cast<const long long*>(v), live);
  const __m256i mag = _mm256_and_si256(bits, Set(0x7FFFFFFFFFFFFFFF));
  const __m256i frac = _mm256_and_si256(mag, Set(kFracMask));
  const __m256i zero = _mm256_setzero_si256();
  const __m256i regular = _mm256_andnot_si256(
      _mm256_cmpeq_epi64(frac, zero),
      _mm256_and_si256(live, GreaterU(Set((std::uint64_t{1076} << 52) - (std::uint64_t{1} << 52)), _mm256_sub_epi64(mag, Set(kFracMask + 1)))));
  const __m256i c = _mm256_or_si256(frac, Set(kFracMask + 1));
  const __m256i e2 = _mm256_sub_epi64(_mm256_srli_epi64(mag, 52), Set(1075));
  const __m256i k = _mm256_srai_epi32(_mm256_mul_epi32(e2, Set(315653)), 20);
  const __m256i nk1 = _mm256_sub_epi64(Set(~std::uint64_t{0}), k);
  const __m256i beta = _mm256_add_epi64(e2, _mm256_srai_epi32(_mm256_mul_epi32(nk1, Set(1741647)), 19));
  const __m256i index = _mm256_slli_epi64(_mm256_sub_epi64(nk1, Set(static_cast<std::uint64_t>(Pow10Table::kMinK))), 1);
  const unsigned regular_bits = static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(regular)));
  const __m256i index0 = _mm256_permute4x64_epi64(index, 0);
  const unsigned same = static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpeq_epi64(index, index0))));
  __m256i gh, gl;
  if ((regular_bits & 1) && (regular_bits & ~same) == 0) {
    const long long i0 = _mm_cvtsi128_si64(_mm256_castsi256_si128(index));
    gh = _mm256_set1_epi64x(table[i0]);
    gl = _mm256_set1_epi64x(table[i0 + 1]);
  } else {
    gh = _mm256_mask_i64gather_epi64(zero, table, index, regular, 8);
    gl = _mm256_mask_i64gather_epi64(zero, table + 1, index, regular, 8);
  }
  const __m256i cs = _mm256_sllv_epi64(c, _mm256_add_epi64(beta, Set(11)));
  __m256i p_lo;
  __m256i p_hi = MulHigh4(cs, gh, &p_lo);
  const __m256i sum = _mm256_add_epi64(p_lo, MulHigh4(cs, gl, nullptr));
  p_hi = _mm256_sub_epi64(p_hi, GreaterU(p_lo, sum));  // the carry (all ones = -1)
  p_lo = sum;
  const __m256i int_y = _mm256_srli_epi64(p_hi, 10);
  const __m256i frac_y = _mm256_or_si256(_mm256_slli_epi64(_mm256_and_si256(p_hi, Set(1023)), 50), _mm256_srli_epi64(p_lo, 14));
  const __m256i width = _mm256_srlv_epi64(gh, _mm256_sub_epi64(Set(3), beta));
  const __m256i upper = _mm256_add_epi64(frac_y, _mm256_srli_epi64(width, 1));
  const __m256i dist = _mm256_and_si256(upper, Set(kOne - 1));
  const __m256i x10 = Times10(frac_y);
  const __m256i x10_frac = _mm256_and_si256(x10, Set(kOne - 1));
  const __m256i near_end = GreaterU(_mm256_sub_epi64(dist, Set(kMargin)), Set(kOne - 2 * kMargin));
  const __m256i near_width = GreaterU(Set(2 * kMargin + 1), _mm256_sub_epi64(dist, _mm256_sub_epi64(width, Set(kMargin))));
  const __m256i tie = GreaterU(Set(20 * kMargin + 1), _mm256_sub_epi64(x10_frac, Set(kOne / 2 - 10 * kMargin)));
  const __m256i undecided = _mm256_or_si256(near_end, _mm256_or_si256(near_width, tie));
  const unsigned done = static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(_mm256_andnot_si256(undecided, regular))));
  const __m256i inside = GreaterU(width, dist);
  const __m256i tens = _mm256_add_epi64(int_y, _mm256_srli_epi64(upper, 60));
  const __m256i nearest = _mm256_add_epi64(
      Times10(int_y), _mm256_add_epi64(_mm256_srli_epi64(x10, 60), _mm256_and_si256(_mm256_srli_epi64(x10, 59), Set(1))));
  const __m256i digits = _mm256_blendv_epi8(nearest, tens, inside);
  const __m256i q = _mm256_sub_epi64(k, inside);  // k + 1 inside
  const __m256i m = _mm256_blendv_epi8(_mm256_sub_epi64(Set(16), GreaterU(nearest, Set(9999999999999999))),
                                       _mm256_sub_epi64(Set(15), GreaterU(tens, Set(999999999999999))), inside);
  // the ASCII step, as Ascii above
  const __m256i d10 = Times10(digits);
  const __m256i d17 = _mm256_blendv_epi8(_mm256_blendv_epi8(digits, d10, _mm256_cmpeq_epi64(m, Set(16))), Times10(d10),
                                         _mm256_cmpeq_epi64(m, Set(15)));
  const __m256i e8 = Set(100000000);
  const __m256i top = _mm256_srli_epi64(MulHigh4(d17, Set(0xABCC77118461CEFDull), nullptr), 26);
  const __m256i lo = _mm256_sub_epi64(d17, _mm256_mul_epu32(top, e8));
  const __m256i first = _mm256_srli_epi64(_mm256_mul_epu32(top, Set(1441151881)), 57);
  const __m256i hi = _mm256_sub_epi64(top, _mm256_mul_epu32(first, e8));
  const __m256i a = EightAscii4(hi), b = EightAscii4(lo);
  const __m256i zeros = _mm256_set1_epi8('0');
  const unsigned nz_a = ~static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(a, zeros)));
  const unsigned nz_b = ~static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(b, zeros)));
  for (std::size_t i = 0; i < 4; ++i) {  // n: 10 + the last non-'0' byte of b, else 2 + that of a, else 1
    const unsigned bb = nz_b >> (8 * i) & 0xFF, ba = nz_a >> (8 * i) & 0xFF;
    out->n[at + i] = bb ? 41 - __builtin_clz(bb) : ba ? 33 - __builtin_clz(ba) : 1;
  }
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out->first + at), first);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out->e + at), _mm256_add_epi64(m, _mm256_sub_epi64(q, Set(1))));
  const __m256i t0 = _mm256_unpacklo_epi64(a, b), t1 = _mm256_unpackhi_epi64(a, b);  // [a0 b0 | a2 b2], [a1 b1 | a3 b3]
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out->rest[at]), _mm256_permute2x128_si256(t0, t1, 0x20));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out->rest[at + 2]), _mm256_permute2x128_si256(t0, t1, 0x31));
  return done;
}

}  // namespace

TWISTFIT_AVX2 unsigned LaneDigits256(const double* v, std::size_t n, Digits8* out) {
  const unsigned low = Lanes4(v, n < 4 ? n : 4, out, 0);
  return n > 4 ? low | Lanes4(v + 4, n - 4, out, 4) << 4 : low;
}

bool LaneDigits256Available() { return CpuHas(CpuFeature::kAvx2); }

bool LaneDigitsAvailable() { return CpuHas(CpuFeature::kAvx512DigitSet); }
#else
unsigned LaneDigits(const double*, std::size_t, Digits8*) { return 0; }
bool LaneDigitsAvailable() { return false; }
unsigned LaneDigits256(const double*, std::size_t, Digits8*) { return 0; }
bool LaneDigits256Available() { return false; }
#endif

}  // namespace twistfit::format_lanes
