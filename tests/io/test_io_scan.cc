// The block scanners of the line splitter (LineSource::Next: the first '\n' or '\r', 16 bytes a
// step) and of the field splitter (SplitSimple: every delimiter of a 16-byte block): a terminator
// or delimiter at every offset around the block borders, LF, CRLF and lone CR, against a byte by
// byte reference written here. A scanner that skips the tail of a block, misreads a mask bit or
// drops the last field fails.
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "twistfit/io/encoding.h"
#include "twistfit/io/rows.h"

namespace twistfit::io {
namespace {

std::vector<std::string> ReferenceLines(const std::string& t) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '\n' || t[i] == '\r') {
      out.push_back(cur);
      cur.clear();
      if (t[i] == '\r' && i + 1 < t.size() && t[i + 1] == '\n') ++i;
    } else {
      cur += t[i];
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

TEST(Scan, LinesEndAtEveryOffsetAroundTheBlockBorders) {
  for (const std::string end : {"\n", "\r\n", "\r"}) {
    for (std::size_t a = 0; a < 40; ++a) {
      std::string text = std::string(a, 'x') + end + std::string(40 - a, 'y') + end + "z" + std::string(a % 17, 'w');
      LineSource src(text, EncodingInfo{}, "t");
      std::vector<std::string> got;
      std::string_view line;
      while (src.Next(&line)) got.emplace_back(line);
      ASSERT_EQ(got, ReferenceLines(text)) << "offset " << a << ", ending " << (end == "\n" ? "LF" : end == "\r" ? "CR" : "CRLF");
    }
  }
}

TEST(Scan, FieldsSplitAtEveryOffsetAroundTheBlockBorders) {
  for (std::size_t n = 0; n < 50; ++n) {
    for (std::size_t step = 1; step < 7; ++step) {
      std::string line;
      for (std::size_t i = 0; i < n; ++i) line += (i % step == step - 1) ? '\t' : static_cast<char>('a' + i % 26);
      std::vector<std::string_view> got;
      SplitSimple(line, '\t', &got);
      std::vector<std::string_view> want;
      std::size_t start = 0;
      for (std::size_t i = 0; i <= line.size(); ++i)
        if (i == line.size() || line[i] == '\t') {
          want.push_back(std::string_view(line).substr(start, i - start));
          start = i + 1;
        }
      ASSERT_EQ(got, want) << "length " << n << ", a TAB every " << step;
    }
  }
}

}  // namespace
}  // namespace twistfit::io
