// The command registry and the usage messages of the built binary (apps/twistfit/dispatch.cc):
// unknown commands with a suggestion and the list, `help [CMD]`, `--version` after a command,
// CLI11's parse errors rephrased as sentences naming the option, and the program name (not the
// build path) in the usage line. Exact messages and exit codes (../shared/docs/cli.md: 2 = bad usage).
#include <gtest/gtest.h>

#include <string>

#include "run.h"

namespace twistfit {
namespace {

using testing::RunTwistfit;
using testing::TwistfitBinary;
const std::string kSlow = std::string(TWISTFIT_SOURCE_DIR) + "/data/examples/apple_pair_slow.txt";
const std::string kHint = "twistfit: 'twistfit help fit' lists its options\n";

bool Has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// The list names every command with its summary, one per line.
void ExpectCommandList(const std::string& text) {
  EXPECT_TRUE(Has(text, "usage: twistfit COMMAND [options]")) << text;
  for (const char* c : {"\n  predict  ", "\n  inspect  ", "\n  convert  ", "\n  fit      "}) EXPECT_TRUE(Has(text, c)) << c << text;
}

TEST(UsageCli, UnknownCommandSuggestsTheNearestAndListsTheCommands) {
  const auto r = RunTwistfit("fitt data.txt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n') + 1), "twistfit: error: unknown command 'fitt'; did you mean 'fit'?\n");
  ExpectCommandList(r.err);
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(Has(RunTwistfit("inpsect x").err, "unknown command 'inpsect'; did you mean 'inspect'?\n"));
  EXPECT_TRUE(Has(RunTwistfit("conv x").err, "unknown command 'conv'; did you mean 'convert'?\n"));
  // Nothing near: no suggestion.
  const auto far = RunTwistfit("frobnicate");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.err.substr(0, far.err.find('\n') + 1), "twistfit: error: unknown command 'frobnicate'\n");
}

TEST(UsageCli, DocumentedCommandsMissingFromTheBuildSaySo) {
  // Names in ../shared/docs/cli.md: until a command's row is in the table it is "not in this build".
  int missing = 0;
  for (const std::string name : {"slip", "batch", "merge", "dem"}) {
    if (RunTwistfit("help " + name).exit_code == 0) continue;  // built
    ++missing;
    const auto r = RunTwistfit(name + " x");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err.substr(0, r.err.find('\n') + 1), "twistfit: error: command '" + name + "' is not in this build of twistfit\n");
    ExpectCommandList(r.err);
  }
  if (missing == 0) GTEST_SKIP() << "every documented command is built";
}

TEST(UsageCli, NoCommandPrintsTheListAndFails) {
  const auto r = RunTwistfit("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n') + 1), "twistfit: error: no command given\n");
  ExpectCommandList(r.err);
}

TEST(UsageCli, HelpListsTheCommandsAndHelpCmdShowsItsOptions) {
  for (const char* args : {"help", "--help", "-h"}) {
    const auto r = RunTwistfit(args);
    EXPECT_EQ(r.exit_code, 0) << args;
    ExpectCommandList(r.out);
    EXPECT_EQ(r.err, "") << args;
  }
  const auto r = RunTwistfit("help fit");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(Has(r.out, "Usage: twistfit fit [OPTIONS] files...")) << r.out;
  EXPECT_TRUE(Has(r.out, "--a-bounds")) << r.out;
  EXPECT_EQ(RunTwistfit("fit --help").out, r.out);  // the same text both ways
  const auto bad = RunTwistfit("help fitt");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(Has(bad.err, "unknown command 'fitt'; did you mean 'fit'?")) << bad.err;
}

TEST(UsageCli, TheUsageLineNamesTheProgramNotTheBuildPath) {
  for (const char* cmd : {"predict", "inspect", "convert", "fit"}) {
    const auto r = RunTwistfit(std::string(cmd) + " --help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_TRUE(Has(r.out, std::string("Usage: twistfit ") + cmd + " [OPTIONS]")) << r.out;
    EXPECT_FALSE(Has(r.out, TwistfitBinary())) << "the build path in the help of " << cmd;
    EXPECT_FALSE(Has(r.out, "apps/twistfit")) << "the build path in the help of " << cmd;
  }
}

TEST(UsageCli, VersionWorksBeforeAndAfterACommand) {
  for (const char* args : {"--version", "fit --version", "predict --version", "inspect --version"}) {
    const auto r = RunTwistfit(args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    EXPECT_EQ(r.out.substr(0, 9), "twistfit ") << args;
    EXPECT_EQ(r.out.back(), '\n');
  }
}

TEST(UsageCli, ParseErrorsAreSentencesThatNameTheOption) {
  auto r = RunTwistfit("fit");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "twistfit: error: no input file given; usage: twistfit fit FILE... [options]\n" + kHint);
  r = RunTwistfit("fit '" + kSlow + "' --a 5mm --json a.json --json b.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "twistfit: error: --json was given 2 times; give it once\n" + kHint);
  r = RunTwistfit("fit '" + kSlow + "' --level high");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "twistfit: error: --level: expected a number, found \"high\"\n" + kHint);
  r = RunTwistfit("fit '" + kSlow + "' --starts 1.5");
  EXPECT_EQ(r.err, "twistfit: error: --starts: expected a whole number, found \"1.5\"\n" + kHint);
  r = RunTwistfit("fit '" + kSlow + "' --a");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n') + 1),
            "twistfit: error: --a needs a value: measured contact radius (fixed, or the mean of a prior with --a-sd)\n");
  r = RunTwistfit("fit '" + kSlow + "' --a 5mm --jsn out.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "twistfit: error: unknown option '--jsn'; did you mean '--json'?\n" + kHint);
  r = RunTwistfit("predict --mu 0.27");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "twistfit: error: --G is required: effective shear modulus of the pair (e.g. 3.42MPa)\n"
                   "twistfit: 'twistfit help predict' lists its options\n");
  for (const auto& e : {r.err, RunTwistfit("fit").err, RunTwistfit("fit x --json a --json b").err}) {
    EXPECT_FALSE(Has(e, "At Most")) << e;
    EXPECT_FALSE(Has(e, "is required\n")) << e;
    EXPECT_FALSE(Has(e, "Run with --help")) << e;
  }
}

TEST(UsageCli, AnOptionBeforeTheCommandIsNamed) {
  const auto r = RunTwistfit("--json fit");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find('\n') + 1), "twistfit: error: unknown option '--json' before the command\n");
}

}  // namespace
}  // namespace twistfit
