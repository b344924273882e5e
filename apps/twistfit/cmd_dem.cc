// twistfit dem — contact parameters for a DEM code from a fit (../shared/docs/cli.md, "dem").
// Exit codes: 0 a law within the tolerance was exported; 1 the job ran but failed: the input's
// status is not ok (nothing written, unless --force), or no law of the code is within the
// tolerance (everything written, marked so); 2 bad usage or unreadable input.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "twistfit/common/error.h"
#include "twistfit/common/names.h"
#include "twistfit/dem/export.h"
#include "twistfit/dem/source.h"

namespace twistfit::cli {
namespace {

struct DemOptions {
  std::string input, group, code, pair, P_range, output, json;
  QuantityOption nu{"", Dimension::kDimensionless, "nu"};
  QuantityOption R{"", Dimension::kLength, "R"};
  QuantityOption twist_max{"", Dimension::kAngle, "twist-max"};
  QuantityOption tolerance{"0.05", Dimension::kDimensionless, "tolerance"};
  bool force = false;
};

// Every option the mapping needs, with why, before any file is read (exit 2).
void CheckGiven(const DemOptions& o) {
  if (o.code.empty()) throw UsageError("--code: which DEM code? known: " + dem::KnownCodes());
  if (!dem::FindCode(o.code)) throw UsageError("--code: unknown code \"" + o.code + "\" (known: " + dem::KnownCodes() + ")");
  if (!o.nu.given())
    throw UsageError("--nu: Poisson's ratio is required: the fit gives the shear modulus G, a DEM code wants "
                     "Young's modulus E = 2 G (1 + nu) and the Hertz stiffness E/(1 - nu^2), and the torsion test "
                     "cannot tell nu (fruit flesh: 0.2-0.49); there is no safe default");
  if (o.pair.empty() || !ValueOf<dem::PairKind>(dem::kPairKinds, o.pair))
    throw UsageError("--pair " + JoinNames<dem::PairKind>(dem::kPairKinds, "|") +
                     " is required: the fit's G and eta are the pair's (1/G = 1/G1 + 1/G2), "
                     "so the material's are 2 G for two identical fruits and G for a fruit on a rigid plate");
  if (!o.R.given()) throw UsageError("--R: the fruit's radius is required: the contact radius a grows with the normal force by Hertz, a = (3 P (R/2)/(4 E*))^(1/3)");
  if (o.P_range.empty()) throw UsageError("--P-range LO:HI is required: the scene's normal forces decide which twisting law is good enough");
  if (!o.twist_max.given()) throw UsageError("--twist-max is required: the scene's largest twist decides how much of the slip the law must get right");
}

void ParsePRange(const std::string& text, dem::Scene* s) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw UsageError("--P-range: expected LO:HI (for example 5N:40N), found \"" + text + "\"");
  s->P_min = ParseQuantity(text.substr(0, colon), Dimension::kForce, "P-range");
  s->P_max = ParseQuantity(text.substr(colon + 1), Dimension::kForce, "P-range");
}

int RunDem(const DemOptions& o) {
  CheckGiven(o);
  dem::Scene scene;
  ParsePRange(o.P_range, &scene);
  scene.R = o.R.si();
  scene.twist_max = o.twist_max.si();
  scene.tolerance = o.tolerance.si();
  const double nu = o.nu.si();
  const bool is_dir = std::filesystem::is_directory(o.input);
  if (!is_dir && !o.group.empty()) throw UsageError("--group: only with a batch output directory, and " + o.input + " is a file");
  if (is_dir && o.group.empty()) throw UsageError("--group: which group of the batch in " + o.input + "? (see its groups.csv)");
  const dem::PairFit fit = is_dir ? dem::ReadBatchGroup(o.input, o.group) : dem::ReadFitJson(o.input);
  if (fit.status != "ok" && !o.force) {
    std::fprintf(stderr, "twistfit dem: %s has status %s: %s; nothing written (--force to use it anyway)\n",
                 fit.source.c_str(), fit.status.c_str(), fit.reason.c_str());
    return 1;
  }
  const dem::Export e = dem::MakeExport(fit, *ValueOf<dem::PairKind>(dem::kPairKinds, o.pair), nu, scene, o.code, TWISTFIT_VERSION);
  const std::string text = dem::FindCode(o.code)->write(e);
  if (!o.json.empty()) WriteOutput(o.json, dem::ToJson(e));
  if (o.json == "-" && (o.output.empty() || o.output == "-")) std::fputs(text.c_str(), stderr);
  else WriteOutput(o.output, text);
  if (!o.output.empty() && o.output != "-") std::fputs(dem::ErrorReport(e, "").c_str(), stderr);
  if (e.status != "ok") {
    std::fprintf(stderr, "twistfit dem: no twisting law of %s is within the tolerance %g: the closest (%s) is off by %.3g\n",
                 o.code.c_str(), scene.tolerance, dem::LawName(e.law().kind), e.law().max_rel_error);
    return 1;
  }
  return 0;
}

}  // namespace

void SetupDem(CLI::App* sub, int* exit_code) {
  auto opt = std::make_shared<DemOptions>();
  sub->add_option("input", opt->input, "A fit JSON (twistfit fit --json) or a batch output directory")->required();
  sub->add_option("--group", opt->group, "The batch group (with a batch directory)");
  sub->add_option("--code", opt->code, "DEM code: " + dem::KnownCodes());
  sub->add_option("--nu", opt->nu.text, "Poisson's ratio of the fruit (required: no default)");
  sub->add_option("--R", opt->R.text, "Fruit (particle) radius, e.g. 35mm");
  sub->add_option("--pair", opt->pair, "What was tested: identical (two fruits) or plate (fruit on a rigid plate)");
  sub->add_option("--P-range", opt->P_range, "The scene's normal forces LO:HI, e.g. 5N:40N");
  sub->add_option("--twist-max", opt->twist_max.text, "The scene's largest twist, e.g. 0.05rad");
  sub->add_option("--tolerance", opt->tolerance.text, "Largest acceptable relative torque error")->capture_default_str();
  sub->add_option("-o,--output", opt->output, "Write the code's input here (atomically) instead of stdout");
  sub->add_option("--json", opt->json, "Write the twistfit.dem/1 JSON here ('-' = stdout)");
  sub->add_flag("--force", opt->force, "Use a fit whose status is not ok");
  sub->callback([opt, exit_code] { *exit_code = RunDem(*opt); });
}

}  // namespace twistfit::cli
