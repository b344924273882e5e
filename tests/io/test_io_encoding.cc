// Protects io/encoding.cc where the sample files cannot: they hold no cp1252-only character
// and no character beyond the Basic Multilingual Plane.
// - Cp1252TableMatchesPython: every byte 0x80..0x9F against Python's cp1252 codec
//   (python3 -c "bytes([b]).decode('cp1252')"; undefined bytes 81 8D 8F 90 9D map to themselves,
//   as the header says). Decoding cp1252 as Latin-1 fails here (0x80 would be U+0080, not €).
// - Cp1252LinesAreTranscoded: €, ‰, en dash and ™ in a header reach the reader as UTF-8.
// - Utf16SurrogatePairs: U+1F34E (red apple) and U+10348 in UTF-16LE and -BE with a BOM, and
//   U+1F34E without one; the code point is 0x10000 + (hi - 0xD800) * 0x400 + (lo - 0xDC00) (RFC 2781, 2.2).
//   A lone surrogate becomes U+FFFD.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "twistfit/io/encoding.h"
#include "twistfit/io/reader.h"

namespace twistfit::io {
namespace {

TEST(Encoding, Cp1252TableMatchesPython) {
  const std::pair<unsigned, std::uint32_t> table[] = {
      {0x80, 0x20AC}, {0x81, 0x0081}, {0x82, 0x201A}, {0x83, 0x0192}, {0x84, 0x201E},
      {0x85, 0x2026}, {0x86, 0x2020}, {0x87, 0x2021}, {0x88, 0x02C6}, {0x89, 0x2030},
      {0x8A, 0x0160}, {0x8B, 0x2039}, {0x8C, 0x0152}, {0x8D, 0x008D}, {0x8E, 0x017D},
      {0x8F, 0x008F}, {0x90, 0x0090}, {0x91, 0x2018}, {0x92, 0x2019}, {0x93, 0x201C},
      {0x94, 0x201D}, {0x95, 0x2022}, {0x96, 0x2013}, {0x97, 0x2014}, {0x98, 0x02DC},
      {0x99, 0x2122}, {0x9A, 0x0161}, {0x9B, 0x203A}, {0x9C, 0x0153}, {0x9D, 0x009D},
      {0x9E, 0x017E}, {0x9F, 0x0178}};
  for (const auto& [b, cp] : table)
    EXPECT_EQ(Cp1252ToUnicode(static_cast<unsigned char>(b)), cp) << std::hex << b;
  // Outside 0x80..0x9F cp1252 is Latin-1: the byte is the code point.
  for (unsigned b : {0x41u, 0xA0u, 0xB5u, 0xB7u, 0xE9u, 0xFFu})
    EXPECT_EQ(Cp1252ToUnicode(static_cast<unsigned char>(b)), b) << std::hex << b;
}

std::vector<std::string> Lines(const std::string& bytes) {
  const EncodingInfo enc = DetectEncoding(bytes, "t.csv");
  LineSource src(bytes, enc, "t.csv");
  std::vector<std::string> out;
  std::string_view line;
  while (src.Next(&line)) out.emplace_back(line);
  return out;
}

TEST(Encoding, Cp1252LinesAreTranscoded) {
  // "Preis \x80, Anteil \x89, 1\x962 \x99" in cp1252: € U+20AC, ‰ U+2030, – U+2013, ™ U+2122.
  const std::string bytes = "Preis \x80, Anteil \x89, 1\x96" "2 \x99\nplain\n";
  EXPECT_EQ(DetectEncoding(bytes, "t.csv").encoding, Encoding::kCp1252);
  const auto lines = Lines(bytes);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "Preis \xE2\x82\xAC, Anteil \xE2\x80\xB0, 1\xE2\x80\x93" "2 \xE2\x84\xA2");
  EXPECT_EQ(lines[1], "plain");
  // Through the whole reader: a cp1252 column name keeps its € (not U+0080).
  const Dataset ds = ReadBuffer("Preis \x80,Torque [mN.m]\n1,2\n", "t.csv");
  EXPECT_EQ(ds.encoding, "cp1252");
  ASSERT_FALSE(ds.steps.empty());
  ASSERT_FALSE(ds.steps[0].columns.empty());
  EXPECT_EQ(ds.steps[0].columns[0].name, "Preis \xE2\x82\xAC");
}

// UTF-16 code units of `units` as bytes, little- or big-endian, optionally with a BOM.
std::string Utf16(const std::vector<std::uint16_t>& units, bool big_endian, bool bom) {
  std::string out;
  auto put = [&](std::uint16_t u) {
    const char hi = static_cast<char>(u >> 8), lo = static_cast<char>(u & 0xFF);
    if (big_endian) out += hi, out += lo;
    else out += lo, out += hi;
  };
  if (bom) put(0xFEFF);
  for (auto u : units) put(u);
  return out;
}

TEST(Encoding, Utf16SurrogatePairs) {
  // "a" U+1F34E "b" U+10348 "\n": U+1F34E = D83C DF4E, U+10348 = D800 DF48.
  const std::vector<std::uint16_t> units = {'a', 0xD83C, 0xDF4E, 'b', 0xD800, 0xDF48, '\n'};
  const std::string want = "a\xF0\x9F\x8D\x8E" "b\xF0\x90\x8D\x88";
  for (bool be : {false, true}) {
    const auto lines = Lines(Utf16(units, be, /*bom=*/true));
    ASSERT_EQ(lines.size(), 1u) << "big-endian " << be;
    EXPECT_EQ(lines[0], want) << "big-endian " << be;
  }
  // Without a BOM the sniffer needs mostly-ASCII text (NULs in every other byte): one
  // astral character after an ASCII header.
  std::vector<std::uint16_t> plain;
  for (char ch : std::string("time;torque;angle\n")) plain.push_back(static_cast<std::uint16_t>(ch));
  for (std::uint16_t u : {std::uint16_t{'x'}, std::uint16_t{0xD83C}, std::uint16_t{0xDF4E}, std::uint16_t{'\n'}})
    plain.push_back(u);
  for (bool be : {false, true}) {
    const std::string bytes = Utf16(plain, be, /*bom=*/false);
    EXPECT_EQ(DetectEncoding(bytes, "t.csv").encoding, be ? Encoding::kUtf16Be : Encoding::kUtf16Le);
    const auto lines = Lines(bytes);
    ASSERT_EQ(lines.size(), 2u) << "big-endian " << be;
    EXPECT_EQ(lines[1], "x\xF0\x9F\x8D\x8E") << "big-endian " << be;
  }
  // A high surrogate followed by a non-surrogate, and a lone low surrogate: U+FFFD each.
  const auto bad = Lines(Utf16({'x', 0xD83C, 'y', 0xDC00, '\n'}, false, true));
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0], "x\xEF\xBF\xBDy\xEF\xBF\xBD");
}

TEST(Encoding, AppendUtf8AtEveryLengthBoundary) {
  // RFC 3629 table: 1 byte to U+007F, 2 to U+07FF, 3 to U+FFFF, 4 to U+10FFFF.
  const std::pair<std::uint32_t, std::string> cases[] = {
      {0x7F, "\x7F"},          {0x80, "\xC2\x80"},          {0x7FF, "\xDF\xBF"},
      {0x800, "\xE0\xA0\x80"}, {0xFFFF, "\xEF\xBF\xBF"},    {0x10000, "\xF0\x90\x80\x80"},
      {0x10FFFF, "\xF4\x8F\xBF\xBF"}};
  for (const auto& [cp, bytes] : cases) {
    std::string out;
    AppendUtf8(out, cp);
    EXPECT_EQ(out, bytes) << std::hex << cp;
  }
}

}  // namespace
}  // namespace twistfit::io
