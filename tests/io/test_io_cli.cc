// The built binary: inspect/convert end to end, JSON keys of ../shared/docs/cli.md, exit codes, error
// strings on stderr, and no output file left behind on failure.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "io_test_util.h"

namespace twistfit::io {
namespace {

using testing::Quote;
using testing::RunTwistfit;
using testing::WriteTemp;

const char kCsv[] = "time (s),Twist (deg),Torque (mN.m),Axial force (N)\n0,0,1,2\n1,90,3,4\n2,180,5,6\n";

TEST(Cli, InspectJsonHasTheDocumentedKeys) {
  const std::string path = WriteTemp("inspect.csv", kCsv);
  const auto r = RunTwistfit("inspect " + Quote(path) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "csv");
  EXPECT_EQ(j["encoding"], "utf-8");
  EXPECT_EQ(j["delimiter"], ",");
  EXPECT_EQ(j["decimal"], ".");
  ASSERT_EQ(j["steps"].size(), 1u);
  const auto& st = j["steps"][0];
  EXPECT_EQ(st["index"], 1);
  EXPECT_EQ(st["name"], "data");
  EXPECT_EQ(st["rows"], 3);
  ASSERT_EQ(st["columns"].size(), 4u);
  const auto& c = st["columns"][2];
  EXPECT_EQ(c["name"], "Torque");
  EXPECT_EQ(c["unit"], "mN.m");
  EXPECT_EQ(c["quantity"], "torque");
  EXPECT_EQ(c["si_unit"], "N.m");
  EXPECT_EQ(c["scale"].get<double>(), 1e-3);
  EXPECT_EQ(st["columns"][1]["quantity"], "angle");
  EXPECT_EQ(st["columns"][3]["quantity"], "normal_force");
  EXPECT_EQ(st["columns"][0]["quantity"], "time");
}

TEST(Cli, InspectTableIsReadable) {
  const std::string path = WriteTemp("inspect2.csv", kCsv);
  const auto r = RunTwistfit("inspect " + Quote(path));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  format csv   encoding utf-8   delimiter ,   decimal .\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("step 1  \"data\"  3 rows  (line 1)  angular velocity derived\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" * 3  Torque "), std::string::npos) << r.out;
}

TEST(Cli, ConvertWritesTheTidySiTableAndReadsBackUnchanged) {
  const std::string path = WriteTemp("conv.csv", kCsv);
  const std::string out = testing::TempDir() + "/conv_out.csv";
  const auto r = RunTwistfit("convert " + Quote(path) + " -o " + Quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = testing::ReadAll(out);
  // 90 deg = pi/2 rad; the derived velocity of a line 90 deg/s is pi/2 rad/s at every point.
  EXPECT_EQ(csv,
            "step,time_s,angle_rad,angular_velocity_rad_s,torque_Nm,normal_force_N\n"
            "1,0,0,1.5707963267948966,0.001,2\n"
            "1,1,1.5707963267948966,1.5707963267948966,0.003,4\n"
            "1,2,3.141592653589793,1.5707963267948966,0.005,6\n");
  EXPECT_NE(r.err.find("angular velocity derived"), std::string::npos) << r.err;
  const auto again = RunTwistfit("convert " + Quote(out));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, csv);
}

TEST(Cli, ConvertStepByNumberAndName) {
  const std::string path = WriteTemp("steps.txt",
                                     "Filename\tx\n[step]\nPeak hold - 1\nTime\tStress\ns\tPa\n1\t2\n\n"
                                     "[step]\nStress relaxation - 2\nTorque\tDisplacement\tStep time\n"
                                     "N.m\trad\ts\n5\t0.5\t1\n");
  const auto by_number = RunTwistfit("convert " + Quote(path) + " --step 2");
  ASSERT_EQ(by_number.exit_code, 0) << by_number.err;
  EXPECT_EQ(by_number.out, "step,time_s,angle_rad,angular_velocity_rad_s,torque_Nm,normal_force_N\n2,1,0.5,,5,\n");
  const auto by_name = RunTwistfit("convert " + Quote(path) + " --step 'Stress relaxation - 2'");
  EXPECT_EQ(by_name.out, by_number.out);
  // Without --step: the steps that have torque (step 1 has none).
  EXPECT_EQ(RunTwistfit("convert " + Quote(path)).out, by_number.out);
}

TEST(Cli, BadInputExitsTwoWithTheLocatedMessageAndNoOutputFile) {
  const std::string path = WriteTemp("bad.csv", "time (s),torque (N.m)\n1,2\n3,abc\n");
  const std::string out = testing::TempDir() + "/never.csv";
  const auto r = RunTwistfit("convert " + Quote(path) + " -o " + Quote(out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "twistfit: error: " + path +
                       ":3:2: expected a number in column \"torque\" (torque), found \"abc\" [dialect: csv, utf-8, "
                       "delimiter ',', decimal '.']\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto i = RunTwistfit("inspect " + Quote(path));
  EXPECT_EQ(i.exit_code, 2);
  const auto missing = RunTwistfit("inspect " + Quote(testing::TempDir() + "/nope.csv"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "twistfit: error: " + testing::TempDir() + "/nope.csv: cannot open file: No such file or directory\n");
}

// Protects reading from a stream: `-` (standard input) and a pipe named as a path (/dev/stdin)
// give what the same bytes give as a regular file, messages name "(standard input)" with the
// line and column, and a directory is refused by name. (Before, every non-regular file was
// refused with "expected a regular file".)
TEST(Cli, StandardInputAndPipesReadLikeAFile) {
  const std::string path = WriteTemp("piped.csv", kCsv);
  const auto file = RunTwistfit("convert " + Quote(path));
  ASSERT_EQ(file.exit_code, 0) << file.err;
  const auto dash = RunTwistfit("convert - < " + Quote(path));
  ASSERT_EQ(dash.exit_code, 0) << dash.err;
  EXPECT_EQ(dash.out, file.out);
  const auto piped = RunTwistfit("convert /dev/stdin", "cat " + Quote(path));
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.out, file.out);

  const auto j_file = nlohmann::json::parse(RunTwistfit("inspect " + Quote(path) + " --json").out);
  const auto dash_json = RunTwistfit("inspect - --json", "cat " + Quote(path));
  ASSERT_EQ(dash_json.exit_code, 0) << dash_json.err;
  auto j_dash = nlohmann::json::parse(dash_json.out);
  EXPECT_EQ(j_dash["path"], "(standard input)");
  j_dash["path"] = j_file["path"];
  EXPECT_EQ(j_dash, j_file);

  const std::string bad = WriteTemp("piped_bad.csv", "time (s),torque (N.m)\n1,2\n3,abc\n");
  const auto b = RunTwistfit("convert - < " + Quote(bad));
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_EQ(b.err,
            "twistfit: error: (standard input):3:2: expected a number in column \"torque\" (torque), found \"abc\" "
            "[dialect: csv, utf-8, delimiter ',', decimal '.']\n");
  EXPECT_EQ(b.out, "");
  const auto closed = RunTwistfit("inspect - <&-");  // (no standard input at all)
  EXPECT_EQ(closed.exit_code, 2);
  EXPECT_EQ(closed.err, "twistfit: error: (standard input): cannot read standard input: Bad file descriptor\n");
  const auto empty = RunTwistfit("inspect - < /dev/null");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_EQ(empty.err, "twistfit: error: (standard input): expected a rheometer export, found an empty file\n");

  const auto dir = RunTwistfit("inspect " + Quote(testing::TempDir()));
  EXPECT_EQ(dir.exit_code, 2);
  EXPECT_EQ(dir.err, "twistfit: error: " + testing::TempDir() + ": expected a file, found a directory\n");
}

TEST(Cli, ConvertWithoutTorqueFails) {
  const std::string path = WriteTemp("notorque.csv", "time (s),Stress (Pa)\n1,2\n");
  const auto r = RunTwistfit("convert " + Quote(path));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "twistfit: error: " + path +
                       ": expected at least one step with a torque column, found none (1 step(s); see `twistfit "
                       "inspect`, or name the torque column with --torque-column)\n");
}

TEST(Cli, UsageErrorsExitTwo) {
  const std::string path = WriteTemp("usage.csv", kCsv);
  const auto r = RunTwistfit("inspect " + Quote(path) + " --decimal x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "twistfit: error: --decimal: expected . or ,, found \"x\"\n");
}

}  // namespace
}  // namespace twistfit::io
