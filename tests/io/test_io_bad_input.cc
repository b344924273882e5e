// One test per row of ../shared/docs/bad-input.md, pinning the decision and the exact message
// (FILE:LINE:COL: expected ..., found ... [dialect]). Line and column numbers are worked out by
// hand from the literal input (1-based physical line, 1-based field).
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.h"
#include "twistfit/common/error.h"
#include "twistfit/io/reader.h"

namespace twistfit::io {
namespace {

using testing::Opts;

const std::string kComma = " [dialect: csv, utf-8, delimiter ',', decimal '.']";

std::string ErrorOf(const std::string& bytes, const ReadOptions& o = {}) {
  try {
    ReadBuffer(bytes, "b.csv", o);
  } catch (const InputError& e) {
    return e.what();
  } catch (const UsageError& e) {
    return std::string("usage: ") + e.what();
  }
  return "no error";
}

bool HasWarning(const Dataset& ds, const std::string& w) {
  for (const auto& x : ds.warnings)
    if (x == w) return true;
  ADD_FAILURE() << "warning not found: " << w << (ds.warnings.empty() ? "" : "\n first: " + ds.warnings[0]);
  return false;
}

// 1
TEST(BadInput, R01_Utf8BomIsStripped) {
  const Dataset ds = ReadBuffer("\xEF\xBB\xBFtime (s),torque (N.m)\n1,2\n", "b.csv");
  EXPECT_EQ(ds.encoding, "utf-8-bom");
  EXPECT_EQ(ds.steps[0].columns[0].name, "time");
  EXPECT_EQ(ds.steps[0].torque_Nm[0], 2.0);
}
// 2
TEST(BadInput, R02_Utf16IsTranscoded) {
  const std::string text = "t (s),M (Nm)\n1,2\n";
  std::string le = "\xFF\xFE", be = "\xFE\xFF";
  for (char c : text) {
    le += c;
    le += '\0';
    be += '\0';
    be += c;
  }
  for (const std::string* bytes : {&le, &be}) {
    const Dataset ds = ReadBuffer(*bytes, "b.csv", Opts([](ReadOptions& o) { o.torque_column = "M"; }));
    EXPECT_EQ(ds.encoding, bytes == &le ? "utf-16le" : "utf-16be");
    EXPECT_EQ(ds.steps[0].torque_Nm[0], 2.0);
  }
}
// 3
TEST(BadInput, R03_Latin1AcceptedInTextButNotInNumbers) {
  const Dataset ds = ReadBuffer("time (s),temp (\xB0" "C),torque (N.m)\n1,caf\xE9,2\n", "b.csv");
  EXPECT_EQ(ds.encoding, "cp1252");
  EXPECT_EQ(ds.steps[0].columns[1].unit, "\xC2\xB0" "C");
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n1,2\xB5\n"),
            "b.csv:2:2: expected a number in column \"torque\" (torque), found \"2\xC2\xB5\""
            " [dialect: csv, cp1252, delimiter ',', decimal '.']");
}
// 4
TEST(BadInput, R04_NulBytesMeanBinary) {
  EXPECT_EQ(ErrorOf(std::string("time,torque\n1,\0\n", 16)),
            "b.csv:2: expected a text export, found a NUL byte at byte offset 14 (binary file?)");
}
// 5-7 are accepted (see PlainCsv.LineEndingsCrLfLoneCrAndNoFinalNewline in test_io_formats.cc).
TEST(BadInput, R05_R06_R07_LineEndings) {
  const Dataset ds = ReadBuffer("time (s),torque (N.m)\r\n1,2\r3,4\n5,6", "b.csv");
  EXPECT_EQ(ds.steps[0].rows, 3u);
  EXPECT_EQ(ds.steps[0].torque_Nm[2], 6.0);
  HasWarning(ds, "mixed line endings (\\n, \\r\\n, \\r); each counts as one line");
}
// 8
TEST(BadInput, R08_TruncatedLastRecordAndOpenQuoteAtEof) {
  EXPECT_EQ(ErrorOf("time (s),torque (N.m),angle (rad)\n1,2,3\n4,5\n"),
            "b.csv:3: expected 3 fields, saw 2 (file may be truncated)" + kComma);
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n1,2\n3,\"4\n5,6\n"),
            "b.csv:3:2: expected a closing quote for the field opened here, found the end of the file" + kComma);
}
// 9
TEST(BadInput, R09_BlankLinesSkippedButCounted) {
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n\n1,2\n   \n3,x\n"),
            "b.csv:5:2: expected a number in column \"torque\" (torque), found \"x\"" + kComma);
}
// 10
TEST(BadInput, R10_PreambleAndSkipOverride) {
  const Dataset ds = ReadBuffer("Instrument: X\nDate: today\ntime (s),torque (N.m)\n1,2\n3,4\n", "b.csv");
  EXPECT_EQ(ds.steps[0].rows, 2u);
  HasWarning(ds, "skipped 2 preamble line(s) above the header row (line 3)");
  ReadOptions o;
  o.skip_lines = 2;
  EXPECT_EQ(ReadBuffer("a,b,c\nd,e,f\ntime (s),torque (N.m)\n1,2\n", "b.csv", o).steps[0].torque_Nm[0], 2.0);
}
// 11
TEST(BadInput, R11_NoHeaderDetectedOrForced) {
  ReadOptions o;
  o.torque_column = "column2";
  o.column_units = {"column2=mN.m"};
  const Dataset ds = ReadBuffer("1,2\n3,4\n", "b.csv", o);
  EXPECT_EQ(ds.steps[0].rows, 2u);
  EXPECT_EQ(ds.steps[0].torque_Nm[1], 4e-3);
  HasWarning(ds, "no header row (the first row is numeric); columns are named column1..column2");
  o.no_header = true;  // forced: the text cell "a" is data, in a column that is not used
  o.torque_column = "#2";
  o.column_units = {"column2=N.m"};
  EXPECT_EQ(ReadBuffer("a,2\n3,4\n", "b.csv", o).steps[0].rows, 2u);
  o.torque_column = "#1";
  o.column_units = {"column1=N.m"};
  EXPECT_EQ(ErrorOf("a,2\n3,4\n", o), "b.csv:1:1: expected a number in column \"column1\" (torque), found \"a\"" + kComma);
}
// 12
TEST(BadInput, R12_UnitsRowOrErrorAtFirstNonNumericCell) {
  const Dataset ds = ReadBuffer("time,torque\ns,mN.m\n1,2\n", "b.csv");
  EXPECT_EQ(ds.steps[0].columns[1].unit, "mN.m");
  EXPECT_EQ(ds.steps[0].torque_Nm[0], 2e-3);
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\ns,1\n2,3\n"),
            "b.csv:2:1: expected a number in column \"time\" (time), found \"s\"" + kComma);
}
// 13
TEST(BadInput, R13_DuplicateNamesAcceptedAmbiguousSelectionFails) {
  const Dataset ds = ReadBuffer("torque (N.m),torque (N.m)\n1,2\n", "b.csv");
  EXPECT_EQ(ds.steps[0].torque_Nm[0], 1.0);
  HasWarning(ds, "step 1: column \"torque\" appears more than once (fields 1 and 2); using field 1");
  EXPECT_EQ(ErrorOf("torque (N.m),torque (N.m)\n1,2\n", Opts([](ReadOptions& o) { o.torque_column = "torque"; })),
            "b.csv:1: expected one column named \"torque\" for --torque-column, found columns 1, 2; select one by "
            "index, e.g. --torque-column '#1'" + kComma);
  EXPECT_EQ(ReadBuffer("torque (N.m),torque (N.m)\n1,2\n", "b.csv", Opts([](ReadOptions& o) { o.torque_column = "#2"; })).steps[0].torque_Nm[0], 2.0);
}
// 14
TEST(BadInput, R14_EmptyHeaderNameBecomesColumnK) {
  const Dataset ds = ReadBuffer("time (s),,torque (N.m)\n1,x,2\n", "b.csv");
  EXPECT_EQ(ds.steps[0].columns[1].name, "column2");
  EXPECT_EQ(ds.steps[0].torque_Nm[0], 2.0);
}
// 15
TEST(BadInput, R15_DecimalCommaSniffedMixedIsAnError) {
  const Dataset ds = ReadBuffer("time (s);torque (N.m)\n1,5;2,25\n", "b.csv");
  EXPECT_EQ(ds.decimal, ",");
  EXPECT_EQ(ds.steps[0].torque_Nm[0], 2.25);
  EXPECT_EQ(ErrorOf("time (s);torque (N.m)\n1,5;2.5\n3.5;4.5\n"),
            "b.csv:2:1: expected one decimal separator in the file, found \"1,5\" here and \"2.5\" elsewhere; use "
            "--decimal . or --decimal , [dialect: csv, utf-8, delimiter ';', decimal '.']");
  ReadOptions o;
  o.decimal = '.';
  EXPECT_EQ(ErrorOf("time (s);torque (N.m)\n1;1,53e4\n", o),
            "b.csv:2:2: expected a number in column \"torque\" (torque), found \"1,53e4\" (decimal comma? use "
            "--decimal ,) [dialect: csv, utf-8, delimiter ';', decimal '.']");
}
// 16
TEST(BadInput, R16_ThousandsSeparatorShowsUpAsRaggedRow) {
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n1,1,000\n"), "b.csv:2: expected 2 fields, saw 3" + kComma);
}
// 17
TEST(BadInput, R17_QuotedFieldsNumbersAndEmbeddedNewlines) {
  const Dataset ds = ReadBuffer("note,\"time (s)\",\"torque (N.m)\"\n\"two\nlines, here\",\"1\",\"2\"\n\"q\"\"uote\",3,4\n", "b.csv");
  ASSERT_EQ(ds.steps[0].rows, 2u);
  EXPECT_EQ(ds.steps[0].torque_Nm[1], 4.0);
  EXPECT_EQ(ErrorOf("note,time (s),torque (N.m)\n\"two\nlines\",1,2\n\"x\",3,y\n"),
            "b.csv:4:3: expected a number in column \"torque\" (torque), found \"y\"" + kComma);
}
// 18
TEST(BadInput, R18_StrayAndRunawayQuotes) {
  EXPECT_EQ(ErrorOf("name,torque (N.m)\n\"pedro\"holanda,1\n"),
            "b.csv:2:1: expected a delimiter or the end of the line after a closing quote, found 'h'" + kComma);
  std::string runaway = "name,torque (N.m)\n\"open,1\n";
  for (int i = 0; i < 40000; ++i) runaway += "0123456789012345678901234567890,1\n";
  EXPECT_EQ(ErrorOf(runaway), "b.csv:2:1: expected a closing quote within 1048576 bytes of the field opened here, "
                              "found none (runaway quote?)" + kComma);
}
// 19
TEST(BadInput, R19_TrailingDelimiterOnEveryRowIsDropped) {
  const Dataset ds = ReadBuffer("time (s),torque (N.m),\n1,2,\n3,4,\n", "b.csv");
  EXPECT_EQ(ds.steps[0].columns.size(), 2u);
  EXPECT_EQ(ds.steps[0].rows, 2u);
  HasWarning(ds, "every row ends with a delimiter; the empty last column is dropped");
}
// 20
TEST(BadInput, R20_RaggedRowsFailOrAreSkippedOnRequest) {
  const std::string text = "time (s),torque (N.m)\n1,2\n3,4,5\n6,7\n";
  EXPECT_EQ(ErrorOf(text), "b.csv:3: expected 2 fields, saw 3" + kComma);
  const Dataset ds = ReadBuffer(text, "b.csv", Opts([](ReadOptions& o) { o.skip_bad_rows = true; }));
  EXPECT_EQ(ds.steps[0].rows, 2u);
  HasWarning(ds, "step 1 (data): skipped 1 row(s) with a wrong field count (first lines 3)");
}
// 21
TEST(BadInput, R21_MissingTokensAreNaNNeverZero) {
  const Dataset ds = ReadBuffer("time (s),torque (N.m)\n1,NA\n2,3\n3,--\n4,\n", "b.csv");
  ASSERT_EQ(ds.steps[0].rows, 4u);
  EXPECT_TRUE(std::isnan(ds.steps[0].torque_Nm[0]));
  EXPECT_TRUE(std::isnan(ds.steps[0].torque_Nm[2]));
  EXPECT_TRUE(std::isnan(ds.steps[0].torque_Nm[3]));
  HasWarning(ds, "step 1 (data): 3 missing torque value(s) kept as NaN (column \"torque\"; first lines 2, 4, 5)");
  // A row with no value in any used column is not a data point.
  const Dataset empty_row = ReadBuffer("time (s),torque (N.m),note\n1,2,a\n,,b\n", "b.csv");
  EXPECT_EQ(empty_row.steps[0].rows, 1u);
  HasWarning(empty_row, "step 1 (data): 1 row(s) with no value in any used column skipped");
}
// 22
TEST(BadInput, R22_InfinityAndOverflowFailUnderflowWarns) {
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n1,inf\n"),
            "b.csv:2:2: expected a finite number in column \"torque\" (torque), found \"inf\"" + kComma);
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n1e999,1\n"),
            "b.csv:2:1: expected a finite number in column \"time\" (time), found \"1e999\"" + kComma);
  const Dataset ds = ReadBuffer("time (s),torque (N.m)\n1,1e-400\n", "b.csv");
  EXPECT_EQ(ds.steps[0].torque_Nm[0], 0.0);
  HasWarning(ds, "step 1 (data): 1 value(s) below the smallest double, read as 0 or subnormal");
}
// 23
TEST(BadInput, R23_NumberSyntax) {
  const Dataset ds = ReadBuffer("time (s),torque (N.m)\n.5, +5.\n1E-0,1.5E+3\n", "b.csv");
  EXPECT_EQ(ds.steps[0].time_s[0], 0.5);
  EXPECT_EQ(ds.steps[0].torque_Nm[0], 5.0);
  EXPECT_EQ(ds.steps[0].torque_Nm[1], 1500.0);
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n1,0x1A\n"),
            "b.csv:2:2: expected a number in column \"torque\" (torque), found \"0x1A\"" + kComma);
}
// 24
TEST(BadInput, R24_HugeLine) {
  std::string text = "time (s),torque (N.m)\n1,";
  text += std::string(2 << 20, '5');
  text += "\n";
  EXPECT_EQ(ErrorOf(text), "b.csv:2: expected lines of at most 1048576 bytes, found a longer line (binary file or "
                           "runaway field?)" + kComma);
}
// 25
TEST(BadInput, R25_CommentLinesOnlyInThePreamble) {
  EXPECT_EQ(ReadBuffer("# a comment\ntime (s),torque (N.m)\n1,2\n", "b.csv").steps[0].rows, 1u);
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n1,2\n# note\n3,4\n"), "b.csv:3: expected 2 fields, saw 1" + kComma);
}
// 26
TEST(BadInput, R26_EmptyFileHeaderOnlyWhitespaceOnly) {
  EXPECT_EQ(ErrorOf(""), "b.csv: expected a rheometer export, found an empty file");
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n"), "b.csv:2: expected data rows after the header, found the end of the file" + kComma);
  EXPECT_EQ(ErrorOf("\n  \n\n"),
            "b.csv:1: expected a delimited table (one of TAB ; , |) with at least 2 columns, found none; use "
            "--delimiter or --format" + kComma);
}

// Units: never a silent scale of 1.
TEST(BadInput, UnknownOrMissingUnitNamesTheColumnAndTheAcceptedUnits) {
  EXPECT_EQ(ErrorOf("time (s),torque (lbf.in)\n1,2\n"),
            "b.csv:1:2: expected a torque unit for column \"torque\" (accepted: N.m, Nm, mN.m, mNm, uN.m, uNm, nN.m, "
            "nNm, g.cm, gf.cm), found \"lbf.in\"" + kComma);
  EXPECT_EQ(ErrorOf("time,torque (N.m)\n1,2\n"),
            "b.csv:1:1: expected a time unit for column \"time\" (accepted: s, ms, min, h), found no unit; give one "
            "with --unit NAME=UNIT" + kComma);
}

// Instrument layouts: truncation inside a TRIOS step, and a bad cell in a RheoCompass interval.
TEST(BadInput, TriosTruncatedStep) {
  const std::string text = "Filename\tx\n[step]\nCreep - 1\nTorque\tStep time\n\xC2\xB5N.m\ts\n1\t2\n3\n";
  try {
    ReadBuffer(text, "t.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t.txt:7: expected 2 fields, saw 1 (file may be truncated) [dialect: trios-text, utf-8, "
                           "delimiter TAB, decimal '.']");
  }
}

TEST(BadInput, OverrideNamingNoColumn) {
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n1,2\n", Opts([](ReadOptions& o) { o.angle_column = "twist"; })),
            "b.csv: expected a column named \"twist\" (column override), found none; step 1 has \"time\", "
            "\"torque\"" + kComma);
}

TEST(BadInput, UnknownFormatAndStep) {
  EXPECT_EQ(ErrorOf("a,b\n", Opts([](ReadOptions& o) { o.format = "xls"; })),
            "usage: --format: expected one of trios-text, trios-csv, trios-lims, rheocompass, rspace, rheowin, csv, "
            "found \"xls\"");
  EXPECT_EQ(ErrorOf("time (s),torque (N.m)\n1,2\n", Opts([](ReadOptions& o) { o.step = "9"; })),
            "usage: --step 9: b.csv has no such step; its steps: 1 \"data\"");
}

}  // namespace
}  // namespace twistfit::io
