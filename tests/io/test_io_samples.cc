// The four real exports in /work/shared/samples. Expected values are read off the files by eye
// (line numbers given) and converted by hand; the files are never copied into the repository.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io_test_util.h"
#include "shared_data.h"
#include "twistfit/io/reader.h"

namespace twistfit::io {
namespace {

using testing::SharedSample;

#define REQUIRE_SAMPLE(path) TWISTFIT_REQUIRE_SHARED(path, "vendor sample")

const ColumnInfo* Used(const Step& s, Quantity q) {
  for (const auto& c : s.columns)
    if (c.used && c.quantity == q) return &c;
  return nullptr;
}

TEST(Samples, TriosArg2Multistep) {
  const std::string path = SharedSample("trios_txt_arg2_multistep.txt");
  REQUIRE_SAMPLE(path);
  const Dataset ds = ReadFile(path);
  EXPECT_EQ(ds.format, "trios-text");
  EXPECT_EQ(ds.encoding, "utf-8");
  EXPECT_EQ(ds.delimiter, "\t");
  EXPECT_EQ(ds.decimal, ".");
  ASSERT_EQ(ds.steps.size(), 22u);  // 22 "[step]" lines
  EXPECT_EQ(ds.steps[0].name, "Peak hold - 1");
  EXPECT_EQ(ds.steps[0].rows, 458u);  // lines 134-591
  const Step& s = ds.steps[6];
  EXPECT_EQ(s.index, 7);
  EXPECT_EQ(s.name, "Stress relaxation - 7");
  EXPECT_EQ(s.rows, 721u);  // lines 1378-2098, blank line 2099
  ASSERT_EQ(s.columns.size(), 6u);
  EXPECT_EQ(s.columns[0].name, "Torque");
  EXPECT_EQ(s.columns[0].unit, "\xC2\xB5N.m");
  EXPECT_EQ(s.columns[0].scale, 1e-6);
  EXPECT_EQ(s.columns[3].name, "Temperature");
  EXPECT_EQ(s.columns[3].quantity, Quantity::kOther);  // the 32768 sentinel column is not read
  EXPECT_EQ(Used(s, Quantity::kAngle)->name, "Displacement");
  EXPECT_EQ(Used(s, Quantity::kTime)->name, "Step time");
  EXPECT_EQ(Used(s, Quantity::kNormalForce)->name, "Axial force");
  EXPECT_EQ(Used(s, Quantity::kAngularVelocity), nullptr);
  ASSERT_EQ(s.torque_Nm.size(), 721u);
  // Line 1378: -183.214  0.00000  0.00000  32768.00  -0.367599  1.50000
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], -183.214e-6);
  EXPECT_EQ(s.angle_rad[0], 0.0);
  EXPECT_EQ(s.time_s[0], 0.0);
  EXPECT_DOUBLE_EQ(s.normal_force_N[0], -0.367599);
  // Line 1379: 3323.10  1.25336e-6  5.44000e-4 ...
  EXPECT_DOUBLE_EQ(s.torque_Nm[1], 3323.10e-6);
  EXPECT_DOUBLE_EQ(s.angle_rad[1], 1.25336e-6);
  EXPECT_DOUBLE_EQ(s.time_s[1], 5.44e-4);
  // Line 2098 (last row): 254.337  4.49419e-3  10670.3  32768.00  -0.658417
  EXPECT_DOUBLE_EQ(s.torque_Nm.back(), 254.337e-6);
  EXPECT_DOUBLE_EQ(s.time_s.back(), 10670.3);
  // No velocity column: derived from Displacement and Step time.
  EXPECT_TRUE(s.angular_velocity_derived);
  ASSERT_EQ(s.angular_velocity_rad_s.size(), 721u);
  for (double w : s.angular_velocity_rad_s) EXPECT_TRUE(std::isfinite(w));
  // Steps without torque carry no torque channel.
  EXPECT_TRUE(ds.steps[0].torque_Nm.empty());
}

TEST(Samples, TriosDhrCreepPrefersMeasuredPlainColumns) {
  const std::string path = SharedSample("trios_txt_dhr_creep.txt");
  REQUIRE_SAMPLE(path);
  const Dataset ds = ReadFile(path);
  ASSERT_EQ(ds.steps.size(), 1u);
  const Step& s = ds.steps[0];
  EXPECT_EQ(s.name, "Creep - 1");
  EXPECT_EQ(s.rows, 483u);  // lines 124-606
  EXPECT_EQ(Used(s, Quantity::kTorque)->name, "Torque");              // not "Torque (step)"
  EXPECT_EQ(Used(s, Quantity::kAngle)->name, "Displacement");         // not "Displacement (step)"
  EXPECT_EQ(Used(s, Quantity::kTime)->name, "Step time");             // not "Time"/"Run time"
  EXPECT_EQ(Used(s, Quantity::kTime)->unit, "min");
  EXPECT_EQ(Used(s, Quantity::kTime)->scale, 60.0);
  EXPECT_EQ(Used(s, Quantity::kAngularVelocity)->name, "Velocity");
  EXPECT_FALSE(s.angular_velocity_derived);
  // Line 124: 1533.98083057255  -0.000685095496010035  0  44.98...  0.134147644042969 ...
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], 1533.98083057255e-6);
  EXPECT_DOUBLE_EQ(s.angular_velocity_rad_s[0], -0.000685095496010035);
  EXPECT_DOUBLE_EQ(s.normal_force_N[0], 0.134147644042969);
  // Line 125: step time 9.06666682567447E-06 min, displacement 5.94310449741897E-07 rad
  EXPECT_DOUBLE_EQ(s.time_s[1], 9.06666682567447e-06 * 60.0);
  EXPECT_DOUBLE_EQ(s.angle_rad[1], 5.94310449741897e-07);
  // The text column "Date and time" is listed but never parsed.
  EXPECT_EQ(s.columns[19].name, "Date and time");
  EXPECT_EQ(s.columns[19].quantity, Quantity::kOther);
}

TEST(Samples, RheoCompassEnglishUtf16TwoTests) {
  const std::string path = SharedSample("rheocompass_en_utf16_relaxation_two_tests.csv");
  REQUIRE_SAMPLE(path);
  const Dataset ds = ReadFile(path);
  EXPECT_EQ(ds.format, "rheocompass");
  EXPECT_EQ(ds.encoding, "utf-16le");
  EXPECT_EQ(ds.decimal, ".");
  ASSERT_EQ(ds.steps.size(), 2u);
  EXPECT_EQ(ds.steps[0].name, "Stress Relaxation 1 / Step strain 1 / interval 1");
  EXPECT_EQ(ds.steps[0].rows, 451u);  // "Interval and data points: 1 451"
  EXPECT_EQ(ds.steps[1].name, "Stress Relaxation / Step strain 1 / interval 1");
  EXPECT_EQ(ds.steps[1].rows, 155u);
  const Step& s = ds.steps[0];
  EXPECT_EQ(Used(s, Quantity::kTorque)->unit, "[mN\xC2\xB7m]");
  EXPECT_EQ(Used(s, Quantity::kTorque)->scale, 1e-3);
  // Line 11: 1  0.100  2.96  74.363  2513.5  0.011214  Dy_auto
  EXPECT_DOUBLE_EQ(s.time_s[0], 0.1);
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], 0.011214e-3);
  // Last line of the file: 155  42.458  3  55.234  1841.2  0.0083292  Dy_auto
  EXPECT_DOUBLE_EQ(ds.steps[1].time_s.back(), 42.458);
  EXPECT_DOUBLE_EQ(ds.steps[1].torque_Nm.back(), 0.0083292e-3);
  EXPECT_TRUE(s.angle_rad.empty());  // no angle channel: no derived velocity either
  EXPECT_FALSE(s.angular_velocity_derived);
}

TEST(Samples, RheoCompassFrenchInvalidPointsAndWaveforms) {
  const std::string path = SharedSample("rheocompass_fr_utf16_laos_flow.csv");
  REQUIRE_SAMPLE(path);
  const Dataset ds = ReadFile(path);
  EXPECT_EQ(ds.decimal, ",");
  ASSERT_EQ(ds.steps.size(), 10u);  // Flow Curve 1 (4 intervals), LAOS 1 (3), Oscillations 1 (3)
  EXPECT_EQ(ds.steps[0].name, "Carbopol 20230906 / Flow Curve 1 / interval 1");
  EXPECT_EQ(ds.steps[0].rows, 60u);
  EXPECT_EQ(ds.steps[1].rows, 0u);    // 20 "(invalide)" points
  EXPECT_EQ(ds.steps[6].rows, 8u);    // LAOS interval 3: 8 points over 4104 lines
  EXPECT_EQ(ds.steps[9].rows, 16u);   // 23 declared, 7 invalid
  const Step& s = ds.steps[0];
  EXPECT_EQ(Used(s, Quantity::kTorque)->name, "Couple");
  EXPECT_EQ(Used(s, Quantity::kNormalForce)->name, "Force Normale");
  EXPECT_EQ(Used(s, Quantity::kTime)->name, "Intervalle Temps");
  // Line 11: 1  1  1  73,196  300  ''  2,21E+04  ''  ''  21,00  2,3981  0,05  Dy_auto
  EXPECT_DOUBLE_EQ(s.time_s[0], 1.0);
  EXPECT_DOUBLE_EQ(s.torque_Nm[0], 2.3981e-3);
  EXPECT_DOUBLE_EQ(s.normal_force_N[0], 0.05);
  // LAOS interval 3, point 1 (line 455): ... 20 (interval time) ... 0,053306  -0,09
  const Step& laos = ds.steps[6];
  EXPECT_DOUBLE_EQ(laos.time_s[0], 20.0);
  EXPECT_DOUBLE_EQ(laos.torque_Nm[0], 0.053306e-3);
  EXPECT_DOUBLE_EQ(laos.normal_force_N[0], -0.09);
  // Point 8: 390  160 ... 0,72331  -0,05
  EXPECT_DOUBLE_EQ(laos.time_s[7], 160.0);
  EXPECT_DOUBLE_EQ(laos.torque_Nm[7], 0.72331e-3);
  bool warned = false;
  for (const auto& w : ds.warnings) warned = warned || w.find("4096 raw-waveform continuation row(s)") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Samples, StepSelectionKeepsOnlyThatStep) {
  const std::string path = SharedSample("trios_txt_arg2_multistep.txt");
  REQUIRE_SAMPLE(path);
  ReadOptions o;
  o.step = "Stress relaxation - 11";
  const Dataset ds = ReadFile(path, o);
  ASSERT_EQ(ds.steps.size(), 22u);
  for (const auto& s : ds.steps) {
    EXPECT_EQ(s.has_data, s.index == 11) << s.index;
    if (s.index != 11) {
      EXPECT_TRUE(s.torque_Nm.empty() && s.time_s.empty());
    }
  }
  EXPECT_EQ(ds.steps[10].torque_Nm.size(), 721u);
  // Line 2910: -99.0064  -0.323217  0.00000 ...
  EXPECT_DOUBLE_EQ(ds.steps[10].torque_Nm[0], -99.0064e-6);
  EXPECT_DOUBLE_EQ(ds.steps[10].angle_rad[0], -0.323217);
}

}  // namespace
}  // namespace twistfit::io
