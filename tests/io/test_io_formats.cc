// Synthetic files for every layout of ../shared/docs/formats.md that has no real sample here. Each file is
// written by the test; expected values are the literals in the file, converted by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "io_test_util.h"
#include "twistfit/common/error.h"
#include "twistfit/io/reader.h"

namespace twistfit::io {
namespace {

using testing::Opts;

const ColumnInfo* Used(const Step& s, Quantity q) {
  for (const auto& c : s.columns)
    if (c.used && c.quantity == q) return &c;
  return nullptr;
}

std::string Utf16Le(const std::string& utf8_ascii_or_latin, bool bom = true) {
  // Test inputs are ASCII plus a few 2-byte UTF-8 characters.
  std::string out = bom ? std::string("\xFF\xFE") : std::string();
  for (std::size_t i = 0; i < utf8_ascii_or_latin.size(); ++i) {
    unsigned cp = static_cast<unsigned char>(utf8_ascii_or_latin[i]);
    if ((cp & 0xE0) == 0xC0) {
      cp = ((cp & 0x1F) << 6) | (static_cast<unsigned char>(utf8_ascii_or_latin[++i]) & 0x3F);
    } else if ((cp & 0xF0) == 0xE0) {
      cp = ((cp & 0x0F) << 12) | ((static_cast<unsigned char>(utf8_ascii_or_latin[i + 1]) & 0x3F) << 6) |
           (static_cast<unsigned char>(utf8_ascii_or_latin[i + 2]) & 0x3F);
      i += 2;
    }
    out += static_cast<char>(cp & 0xFF);
    out += static_cast<char>(cp >> 8);
  }
  return out;
}

std::string Utf16Be(const std::string& s) {
  std::string le = Utf16Le(s, false), out = "\xFE\xFF";
  for (std::size_t i = 0; i + 1 < le.size(); i += 2) {
    out += le[i + 1];
    out += le[i];
  }
  return out;
}

TEST(TriosCsv, StepsNamesUnitsAndQuotedCells) {
  const std::string text =
      "Filename,sample\n"
      "Procedure name,Peak hold\n"
      ",Flow sweep\n"
      "[step]\n"
      "Stress relaxation - 1\n"
      "Torque,Displacement,Step time,\"Comment, free\",Axial force\n"
      "\xC2\xB5N.m,rad,s,,N\n"
      "12.5,1.0e-3,0.5,\"a, b\",-0.25\n"
      "13.5,2.0e-3,1.5,x,-0.5\n"
      "\n"
      "[step]\n"
      "Amplitude sweep - 2\n"
      "Oscillation torque,Oscillation displacement,Step time\n"
      "mN.m,mrad,min\n"
      "1,2,3\n";
  const Dataset ds = ReadBuffer(text, "t.csv");
  EXPECT_EQ(ds.format, "trios-csv");
  EXPECT_EQ(ds.delimiter, ",");
  ASSERT_EQ(ds.steps.size(), 2u);
  const Step& s = ds.steps[0];
  EXPECT_EQ(s.rows, 2u);
  EXPECT_EQ(s.columns[3].name, "Comment, free");
  EXPECT_DOUBLE_EQ(s.torque_Nm[1], 13.5e-6);
  EXPECT_DOUBLE_EQ(s.angle_rad[1], 2.0e-3);
  EXPECT_DOUBLE_EQ(s.normal_force_N[0], -0.25);
  const Step& t = ds.steps[1];
  EXPECT_EQ(t.name, "Amplitude sweep - 2");
  EXPECT_DOUBLE_EQ(t.torque_Nm[0], 1e-3);
  EXPECT_DOUBLE_EQ(t.angle_rad[0], 2e-3);
  EXPECT_DOUBLE_EQ(t.time_s[0], 180.0);
}

TEST(TriosLims, GramCentimetreTorqueHexCellsAndNoBlankBetweenSteps) {
  const std::string text =
      "[Version]\n"
      "TA Instruments LIMS export format version\t0\n"
      "[Header]\n"
      "Document ID\txxx\n"
      "[Step]\n"
      "Step name\tFrequency sweep (150.0 \xC2\xB0" "C)\n"
      "Number of points\t3\n"
      "Variables\tRun time\tOscillation displacement (cmd)\tOscillation displacement\tTorque\tStatus bits\tVelocity\tDate\n"
      "Units\ts\trad\trad\tg.cm\t\trad/s\t\n"
      "Data point\t1.5\t0.5\t0.25\t100\t0xB6453\t0.125\t6/26/2023 1:43:31 PM\n"
      "Data point\t2.5\t0.5\t0.26\t200\t0x110\t0.25\tFRT\n"
      "Data point\t3.5\t0.5\t0.27\t300\t\t0.5\t\n"
      "[Step]\n"
      "Step name\tSecond\n"
      "Number of points\t1\n"
      "Variables\tTorque\tTime\n"
      "Units\tg.cm\ts\n"
      "Data point\t1\t2\n";
  const Dataset ds = ReadBuffer(text, "lims.txt");
  EXPECT_EQ(ds.format, "trios-lims");
  ASSERT_EQ(ds.steps.size(), 2u);
  const Step& s = ds.steps[0];
  EXPECT_EQ(s.name, "Frequency sweep (150.0 \xC2\xB0" "C)");
  EXPECT_EQ(s.rows, 3u);  // the last row of a step is kept (hermes-rheo drops it)
  EXPECT_EQ(Used(s, Quantity::kAngle)->name, "Oscillation displacement");  // measured beats (cmd)
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], 100 * 9.80665e-5);
  EXPECT_DOUBLE_EQ(s.torque_Nm[2], 300 * 9.80665e-5);
  EXPECT_DOUBLE_EQ(s.angle_rad[2], 0.27);
  EXPECT_DOUBLE_EQ(s.angular_velocity_rad_s[1], 0.25);
  EXPECT_DOUBLE_EQ(s.time_s[2], 3.5);
  EXPECT_EQ(ds.steps[1].rows, 1u);
  // The angle exists only as an oscillation amplitude, the torque only as a plain reading: said.
  ASSERT_EQ(ds.warnings.size(), 1u);
  EXPECT_EQ(ds.warnings[0], "step 1 (Frequency sweep (150.0 \xC2\xB0" "C)): the angle is an oscillation amplitude but "
                            "the torque is not: they are different kinds of quantity; name the pair with --torque-column "
                            "and --angle-column");
}

const char kCompact[] =
    "Test:\tHC1_stressrelaxation_20C_10\r\n"
    "Result:\tStep strain\r\n"
    "Interval:\t1\r\n"
    "Point No.\tTime\tDeflection Angle\tTorque\tTemperature\tStatus\r\n"
    "\t\t\t\t\t\r\n"
    "\t[s]\t[mrad]\t[\xC2\xB5N\xC2\xB7m]\t[\xC2\xB0" "C]\t\r\n"
    "1\t0,010\t1,5\t0,02406\t20,00\tDy_auto\r\n"
    "2\t0,020\t3,5\t0,04812\t20,00\tDy_auto\r\n"
    "Interval:\t2\r\n"
    "Point No.\tTime\tDeflection Angle\tTorque\tTemperature\tStatus\r\n"
    "\t\t\t\t\t\r\n"
    "\t[s]\t[mrad]\t[\xC2\xB5N\xC2\xB7m]\t[\xC2\xB0" "C]\t\r\n"
    "1\t1,010\t2,5\t1E-03\t20,00\tM- \r\n";

TEST(RheoCompass, CompactLayoutUtf16DecimalComma) {
  const Dataset ds = ReadBuffer(Utf16Le(kCompact), "compact.csv");
  EXPECT_EQ(ds.format, "rheocompass");
  EXPECT_EQ(ds.encoding, "utf-16le");
  EXPECT_EQ(ds.decimal, ",");
  ASSERT_EQ(ds.steps.size(), 2u);
  EXPECT_EQ(ds.steps[0].name, "HC1_stressrelaxation_20C_10 / Step strain / interval 1");
  const Step& s = ds.steps[0];
  ASSERT_EQ(s.rows, 2u);
  EXPECT_DOUBLE_EQ(s.time_s[1], 0.02);
  EXPECT_DOUBLE_EQ(s.angle_rad[1], 3.5e-3);
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], 0.02406e-6);
  // Velocity derived from angle and time: 2 points -> the slope of the line through them.
  EXPECT_TRUE(s.angular_velocity_derived);
  EXPECT_NEAR(s.angular_velocity_rad_s[0], (3.5e-3 - 1.5e-3) / 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(ds.steps[1].torque_Nm[0], 1e-9);
}

TEST(RheoCompass, Utf16BigEndianAndUtf8BomGiveTheSameData) {
  const Dataset le = ReadBuffer(Utf16Le(kCompact), "a.csv");
  const Dataset be = ReadBuffer(Utf16Be(kCompact), "b.csv");
  const Dataset bom = ReadBuffer(std::string("\xEF\xBB\xBF") + kCompact, "c.csv");
  const Dataset nobom = ReadBuffer(Utf16Le(kCompact, false), "d.csv");
  EXPECT_EQ(be.encoding, "utf-16be");
  EXPECT_EQ(bom.encoding, "utf-8-bom");
  EXPECT_EQ(nobom.encoding, "utf-16le");
  for (const Dataset* d : {&be, &bom, &nobom}) {
    ASSERT_EQ(d->steps.size(), 2u);
    EXPECT_EQ(d->steps[0].torque_Nm, le.steps[0].torque_Nm);
    EXPECT_EQ(d->steps[0].columns[3].unit, "[\xC2\xB5N\xC2\xB7m]");
  }
}

TEST(RheoCompass, ExcelResaveCp1252QuotedPaddedLines) {
  const std::string text =
      "Project:\t\"Viscosity Curve | DESKTOP-4HEH0CM, 8/1/2019 | 1\"\t\t\t\t\t\t\n"
      "\t\t\t\t\t\t\t\n"
      "Test:\t\"Viscosity Curve 1\"\t\t\t\t\t\t\n"
      "\t\t\t\t\t\t\t\n"
      "Result:\tFlow\t\t\t\t\t\t\n"
      "Interval and data points:\t1\t2\t\t\t\t\t\n"
      "Interval data:\tPoint No.\tTime\tShear Rate\tShear Stress\tViscosity\tTorque\tStatus\n"
      "\t\tConstant component\t\t\t\t\t\n"
      "\t\t[s]\t[1/s]\t[Pa]\t[mPa\xB7s]\t[\xB5N\xB7m]\t\n"
      "\t1\t10\t0.01\t-0.00022404\t-22.4\t-0.0073426\tDy_auto\n"
      "\t2\t20\t0.02\t0.0001\t1\t0.5\t\"ME-,taD,TruStrain\x99\"\n"
      "\t\t\t\t\t\t\t\n";
  const Dataset ds = ReadBuffer(text, "excel.txt");
  EXPECT_EQ(ds.format, "rheocompass");
  EXPECT_EQ(ds.encoding, "cp1252");
  ASSERT_EQ(ds.steps.size(), 1u);
  const Step& s = ds.steps[0];
  EXPECT_EQ(s.name, "Viscosity Curve 1 / Flow / interval 1");
  EXPECT_EQ(s.rows, 2u);
  EXPECT_EQ(Used(s, Quantity::kTorque)->unit, "[\xC2\xB5N\xC2\xB7m]");  // cp1252 B5 B7 -> U+00B5 U+00B7
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], -0.0073426e-6);
  EXPECT_DOUBLE_EQ(s.time_s[1], 20.0);
  EXPECT_TRUE(ds.warnings.empty()) << ds.warnings[0];
}

TEST(RheoCompass, SpeedInRpmAndGermanKeywords) {
  const std::string text =
      "Projekt:\tP\n"
      "Test:\tT\n"
      "Ergebnis:\tR\n"
      "Intervall und Datenpunkte:\t1\t2\n"
      "Intervalldaten:\tPoint No.\tIntervallzeit\tDrehzahl\tDrehmoment\tNormalkraft\n"
      "\t\t\t\t\t\n"
      "\t\t[s]\t[1/min]\t[mN\xC2\xB7m]\t[N]\n"
      "\t1\t1,5\t60\t2\t-1\n"
      "\t2\t2,5\t30\t4\t-2\n";
  const Dataset ds = ReadBuffer(text, "de.txt");
  ASSERT_EQ(ds.steps.size(), 1u);
  const Step& s = ds.steps[0];
  EXPECT_DOUBLE_EQ(s.angular_velocity_rad_s[0], 2 * std::numbers::pi);  // 60 rpm
  EXPECT_DOUBLE_EQ(s.time_s[1], 2.5);
  EXPECT_DOUBLE_EQ(s.torque_Nm[1], 4e-3);
  EXPECT_DOUBLE_EQ(s.normal_force_N[1], -2.0);
}

TEST(Rspace, ActionNameStepsDecimalCommaThreeDigitExponents) {
  const std::string text =
      "Action Name;Time (sequence)(s);Time (action)(s);Shear modulus (elastic component)(Pa);Normal force(N);Torque(N m);Angular displacement(rad);Temperature(\xC2\xB0" "C)\n"
      "Pre Shear Initial;112,3;1,000;;0,2044;1,284E-003;4,516;20,93\n"
      "Pre Shear Initial;113,3;2,000;;0,2044;1,300E-003;4,600;20,93\n"
      "Oscillation Single Frequency (5);4,273E+003;0,07812;;0,1851;2,444E-006;0,000;21,00\n";
  const Dataset ds = ReadBuffer(text, "rspace.csv");
  EXPECT_EQ(ds.format, "rspace");
  EXPECT_EQ(ds.decimal, ",");
  ASSERT_EQ(ds.steps.size(), 2u);
  EXPECT_EQ(ds.steps[0].name, "Pre Shear Initial");
  EXPECT_EQ(ds.steps[1].name, "Oscillation Single Frequency (5)");
  const Step& s = ds.steps[0];
  EXPECT_EQ(s.columns[3].name, "Shear modulus (elastic component)");  // the last (...) is the unit
  EXPECT_EQ(s.columns[3].unit, "Pa");
  EXPECT_EQ(Used(s, Quantity::kTime)->name, "Time (action)");
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], 1.284e-3);
  EXPECT_DOUBLE_EQ(s.angle_rad[1], 4.6);
  EXPECT_DOUBLE_EQ(s.time_s[1], 2.0);
  EXPECT_DOUBLE_EQ(ds.steps[1].time_s[0], 0.07812);
  EXPECT_DOUBLE_EQ(ds.steps[1].torque_Nm[0], 2.444e-6);
}

TEST(RheoWin, Latin1SegmentsInlineUnitsAndSpaceForMissing) {
  const std::string text =
      "C:\\Users\\Public\\Documents\\Thermo\\RheoWin\\Data\\2017\\teste5 13.56.21.rwd\n"
      "Company / Operator: UNICAMP / IQ\n"
      "Date / Time / Version: 11.10.2017 / 13:47:12 / HAAKE RheoWin 4.63.0003\n"
      "Substance / Sample no: teste5 / \n"
      "\n"
      ";GP in 1/s;M in \xB5Nm;phi / rad;n in 1/min;T in \xB0" "C;t in s;t_seg in s;\n"
      "1|1; ;150;0,5; ;17,82;7,233;1,5;\n"
      "1|2;0,1;250;0,75;6;17,82;8,233;2,5;\n"
      "3|1;0,0009999;350; ;12;13,50;244,6;33,01;\n";
  const Dataset ds = ReadBuffer(text, "rheo5.txt");
  EXPECT_EQ(ds.format, "rheowin");
  EXPECT_EQ(ds.encoding, "cp1252");
  ASSERT_EQ(ds.steps.size(), 2u);
  EXPECT_EQ(ds.steps[0].name, "segment 1");
  EXPECT_EQ(ds.steps[1].name, "segment 3");
  const Step& s = ds.steps[0];
  EXPECT_EQ(s.rows, 2u);
  EXPECT_EQ(Used(s, Quantity::kTime)->name, "t_seg");
  EXPECT_EQ(Used(s, Quantity::kTorque)->unit, "\xC2\xB5Nm");
  EXPECT_DOUBLE_EQ(s.torque_Nm[1], 250e-6);
  EXPECT_DOUBLE_EQ(s.angle_rad[1], 0.75);
  EXPECT_TRUE(std::isnan(s.angular_velocity_rad_s[0]));  // " " is missing, not 0
  EXPECT_DOUBLE_EQ(s.angular_velocity_rad_s[1], 6 * 2 * std::numbers::pi / 60);
  EXPECT_TRUE(std::isnan(ds.steps[1].angle_rad[0]));
  EXPECT_DOUBLE_EQ(ds.steps[1].time_s[0], 33.01);
}

TEST(PlainCsv, UnitsInNamesThreeSpellings) {
  const Dataset ds = ReadBuffer("Time (s),Torque (mN.m),Angle [deg],Speed(rpm)\n0,1,90,30\n0.5,2,180,60\n", "a.csv");
  EXPECT_EQ(ds.format, "csv");
  ASSERT_EQ(ds.steps.size(), 1u);
  const Step& s = ds.steps[0];
  EXPECT_DOUBLE_EQ(s.torque_Nm[1], 2e-3);
  EXPECT_DOUBLE_EQ(s.angle_rad[0], std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(s.angular_velocity_rad_s[1], 2 * std::numbers::pi);
  const Dataset b = ReadBuffer("Time [ms]\tTorque [mN\xC2\xB7m]\tTwist [mrad]\n1\t3\t4\n", "b.tsv");
  EXPECT_EQ(b.delimiter, "\t");
  EXPECT_DOUBLE_EQ(b.steps[0].time_s[0], 1e-3);
  EXPECT_DOUBLE_EQ(b.steps[0].torque_Nm[0], 3e-3);
  const Dataset c = ReadBuffer("Time(h);Torque(N m);Normal force(kN)\n1,5;2,5;0,5\n", "c.csv");
  EXPECT_EQ(c.delimiter, ";");
  EXPECT_EQ(c.decimal, ",");
  EXPECT_DOUBLE_EQ(c.steps[0].time_s[0], 5400.0);
  EXPECT_DOUBLE_EQ(c.steps[0].torque_Nm[0], 2.5);
  EXPECT_DOUBLE_EQ(c.steps[0].normal_force_N[0], 500.0);
}

TEST(PlainCsv, UnitsRowAndRheoPlusTable) {
  // pyRheo ec_solution table: ';', decimal comma, units row in brackets, Speed in 1/min, uNm.
  const Dataset ds = ReadBuffer(
      "Shear Rate;Shear Stress;Viscosity;Speed;Torque\r\n[1/s];[Pa];[Pa\xC2\xB7s];[1/min];[\xC2\xB5Nm]\r\n"
      "0,1;0,00442;0,0442;0,0167;0,0181\r\n",
      "ec.csv");
  ASSERT_EQ(ds.steps.size(), 1u);
  const Step& s = ds.steps[0];
  EXPECT_EQ(s.rows, 1u);
  EXPECT_EQ(s.columns[4].unit, "[\xC2\xB5Nm]");
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], 0.0181e-6);
  EXPECT_DOUBLE_EQ(s.angular_velocity_rad_s[0], 0.0167 * 2 * std::numbers::pi / 60);
}

TEST(PlainCsv, PreambleCommentsAndBlankLinesAreSkipped) {
  const Dataset ds = ReadBuffer(
      "# exported by hand\nSample: apple 3\nOperator: me\n\ntime_s,torque_Nm\n\n0,1\n\n1,2\n", "p.csv");
  ASSERT_EQ(ds.steps.size(), 1u);
  EXPECT_EQ(ds.steps[0].rows, 2u);
  EXPECT_EQ(ds.preamble_lines, 4u);
  ASSERT_FALSE(ds.warnings.empty());
  EXPECT_EQ(ds.warnings[0], "skipped 4 preamble line(s) above the header row (line 5)");
}

TEST(PlainCsv, OwnConvertOutputReadsBackWithItsStepNumbers) {
  const Dataset ds = ReadBuffer(
      "step,time_s,angle_rad,angular_velocity_rad_s,torque_Nm,normal_force_N\n"
      "7,0,0,,0.5,\n7,1,0.25,0.1,1e-06,-1\n11,0,1,2,3,4\n",
      "own.csv");
  ASSERT_EQ(ds.steps.size(), 2u);
  EXPECT_EQ(ds.steps[0].index, 7);
  EXPECT_EQ(ds.steps[1].index, 11);
  EXPECT_TRUE(std::isnan(ds.steps[0].angular_velocity_rad_s[0]));
  EXPECT_EQ(ds.steps[0].torque_Nm[1], 1e-06);
  EXPECT_EQ(ds.steps[1].normal_force_N[0], 4.0);
  EXPECT_FALSE(ds.steps[0].angular_velocity_derived);
}

TEST(PlainCsv, LineEndingsCrLfLoneCrAndNoFinalNewline) {
  const std::string rows[] = {"t (s),M (N.m)\r\n1,2\r\n3,4\r\n", "t (s),M (N.m)\r1,2\r3,4", "t (s),M (N.m)\n1,2\r\n3,4\r"};
  for (const auto& r : rows) {
    const Dataset ds = ReadBuffer(r, "e.csv", Opts([](ReadOptions& o) { o.torque_column = "M"; }));
    ASSERT_EQ(ds.steps[0].rows, 2u) << r;
    EXPECT_EQ(ds.steps[0].torque_Nm[1], 4.0);
    EXPECT_EQ(ds.steps[0].time_s[1], 3.0);
  }
  const Dataset mixed = ReadBuffer(rows[2], "e.csv", Opts([](ReadOptions& o) { o.torque_column = "M"; }));
  ASSERT_EQ(mixed.warnings.size(), 1u);
  EXPECT_EQ(mixed.warnings[0], "mixed line endings (\\n, \\r\\n, \\r); each counts as one line");
}

TEST(Overrides, ColumnByNameOrIndexAndUnitOption) {
  ReadOptions o;
  o.torque_column = "#3";
  o.time_column = "clock";
  o.column_units = {"clock=ms", "moment=mN.m"};
  const Dataset ds = ReadBuffer("clock,Torque (N.m),moment\n5,1,2\n", "o.csv", o);
  const Step& s = ds.steps[0];
  EXPECT_EQ(Used(s, Quantity::kTorque)->name, "moment");
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], 2e-3);
  EXPECT_DOUBLE_EQ(s.time_s[0], 5e-3);
}

TEST(Velocity, LeastSquaresWindowIsExactForLinesAndCentredParabolas) {
  // Uneven time steps, angle linear in time: every point gets the slope.
  std::vector<double> t = {0, 0.1, 0.35, 0.4, 0.9, 1.0, 1.7};
  std::vector<double> a;
  for (double x : t) a.push_back(0.3 * x - 1);
  const Dataset ds = [&] {
    std::string csv = "time (s),angle (rad)\n";
    for (std::size_t i = 0; i < t.size(); ++i) csv += std::to_string(t[i]) + "," + std::to_string(a[i]) + "\n";
    return ReadBuffer(csv, "v.csv");
  }();
  const Step& s = ds.steps[0];
  ASSERT_TRUE(s.angular_velocity_derived);
  for (double w : s.angular_velocity_rad_s) EXPECT_NEAR(w, 0.3, 1e-12);
  // Uniform grid, angle = t^2: the centred 5-point slope is exactly 2 t at interior points.
  std::string csv = "time (s),angle (rad)\n";
  for (int i = 0; i < 9; ++i) csv += std::to_string(i * 0.5) + "," + std::to_string(i * 0.5 * i * 0.5) + "\n";
  const Step q = ReadBuffer(csv, "q.csv").steps[0];
  for (int i = 2; i < 7; ++i) EXPECT_NEAR(q.angular_velocity_rad_s[static_cast<std::size_t>(i)], 2 * i * 0.5, 1e-12) << i;
}

TEST(PlainCsv, RheoPlusMeasPtsTableWithKeyLines) {
  // R loader layout (../shared/docs/formats.md 2e): key lines, then "Meas. Pts." names, a units row that
  // starts with a TAB, decimal comma.
  const Dataset ds = ReadBuffer(
      "Name:\tec_solution\nMeasuring Date/Time:\t1.1.2020\nNumber of Data Points:\t\t\t2\n\n"
      "Meas. Pts.\tShear Rate\tShear Stress\tViscosity\tSpeed\tTorque\tStatus\n"
      "\t[1/s]\t[Pa]\t[Pa\xC2\xB7s]\t[1/min]\t[\xC2\xB5Nm]\t\n"
      "1\t0,1\t0,00442\t0,0442\t0,0167\t0,0181\tDy_auto\n"
      "2\t0,2\t0,00884\t0,0442\t0,0334\t0,0362\tDy_auto\n",
      "rheoplus.txt");
  EXPECT_EQ(ds.format, "csv");
  EXPECT_EQ(ds.delimiter, "\t");
  EXPECT_EQ(ds.decimal, ",");
  EXPECT_EQ(ds.preamble_lines, 4u);
  ASSERT_EQ(ds.steps.size(), 1u);
  const Step& s = ds.steps[0];
  ASSERT_EQ(s.rows, 2u);
  EXPECT_DOUBLE_EQ(s.torque_Nm[1], 0.0362e-6);
  EXPECT_DOUBLE_EQ(s.angular_velocity_rad_s[1], 0.0334 * 2 * std::numbers::pi / 60);
}

TEST(TriosText, CrLfAndTrailingTabsAndEmptyUnits) {
  const std::string text =
      "Filename\tx\r\n[step]\r\nCreep - 1\r\nTorque\tVelocity\tTan(delta)\tModulus\r\n"
      "N.m\trad/s\t\t\r\n1\t2\t3\t\r\n4\t5\t6\t\r\n\r\n";
  const Dataset ds = ReadBuffer(text, "crlf.txt");
  EXPECT_EQ(ds.format, "trios-text");
  ASSERT_EQ(ds.steps.size(), 1u);
  EXPECT_EQ(ds.steps[0].rows, 2u);
  EXPECT_EQ(ds.steps[0].torque_Nm[1], 4.0);
  EXPECT_EQ(ds.steps[0].angular_velocity_rad_s[1], 5.0);
  EXPECT_EQ(ds.steps[0].columns[2].unit, "");
}

TEST(RheoCompass, CommaAndSemicolonDelimitedVariants) {
  // ../shared/docs/formats.md 2d: "Interval and data points:,<i>,<n>" and ",,[s],..." comma CSV; snpl's ';'.
  const Dataset c = ReadBuffer(
      "Test:,T\nResult:,R\nInterval and data points:,1,2\nInterval data:,Point No.,Time,Torque\n,,,\n,,[s],[mN\xC2\xB7m]\n"
      ",1,0.5,2\n,2,1.5,4\n",
      "comma.csv");
  EXPECT_EQ(c.format, "rheocompass");
  EXPECT_EQ(c.delimiter, ",");
  ASSERT_EQ(c.steps.size(), 1u);
  EXPECT_EQ(c.steps[0].rows, 2u);
  EXPECT_DOUBLE_EQ(c.steps[0].torque_Nm[1], 4e-3);
  const Dataset s = ReadBuffer(
      "Test:;T\nResult:;R\nInterval and data points:;1;1\nInterval data:;Point No.;Time;Torque\n;;;\n;;[s];[mN\xC2\xB7m]\n"
      ";1;0,5;2,5\n",
      "semi.csv");
  EXPECT_EQ(s.delimiter, ";");
  EXPECT_EQ(s.decimal, ",");
  EXPECT_DOUBLE_EQ(s.steps[0].torque_Nm[0], 2.5e-3);
  EXPECT_DOUBLE_EQ(s.steps[0].time_s[0], 0.5);
}

TEST(TriosText, LargeMappedFileReleasesConsumedPagesAndReadsEveryRow) {
  // > 8 MB, so the reader hands consumed pages back while it reads (encoding.h); every row and
  // the values at the very end must still be right.
  std::string text = "Filename\tbig\n[step]\nStress relaxation - 1\nTorque\tDisplacement\tStep time\n\xC2\xB5N.m\trad\ts\n";
  const int n = 700000;  // about 14 MB
  for (int i = 0; i < n; ++i) text += std::to_string(i) + "\t" + std::to_string(i % 1000) + "e-6\t" + std::to_string(i) + "\n";
  const std::string path = testing::WriteTemp("big_trios.txt", text);
  const Dataset ds = ReadFile(path);
  ASSERT_EQ(ds.steps.size(), 1u);
  ASSERT_EQ(ds.steps[0].rows, static_cast<std::size_t>(n));
  EXPECT_DOUBLE_EQ(ds.steps[0].torque_Nm.back(), (n - 1) * 1e-6);
  EXPECT_DOUBLE_EQ(ds.steps[0].angle_rad.back(), ((n - 1) % 1000) * 1e-6);
  EXPECT_DOUBLE_EQ(ds.steps[0].time_s.back(), n - 1);
  EXPECT_NEAR(ds.steps[0].angular_velocity_rad_s[600500], 1e-6, 1e-12);  // d(i % 1000 * 1e-6 rad)/d(i s), away from a wrap
}

}  // namespace
}  // namespace twistfit::io
