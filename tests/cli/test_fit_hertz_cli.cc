// `twistfit fit --hertz` on the bundled slow example (data/examples; the fit CLI tests' files).
// Protected: with nu= (E* from the pair's G) the result is never `ok` (exit 1), mu and G carry no
// interval, the JSON names their range along the null direction and the warning names the
// confounding, the bound that stops the solver and what to give instead (Estar=, a measured a);
// with Estar= the contact radius is reported as `parameters.a` (status "derived") equal to the
// closed form a = (3 P R_rel/(4 E*))^(1/3) (Johnson 1985, Eq. 4.22; two fruits: R_rel = R/2) at the
// mean load the JSON reports, computed here with std::pow.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "fit_examples.h"

namespace twistfit {
namespace {

using namespace twistfit::testing;

bool AnyWarningHas(const nlohmann::json& j, const std::string& s) {
  for (const auto& w : j["warnings"])
    if (w.get<std::string>().find(s) != std::string::npos) return true;
  return false;
}

TEST(FitHertzCli, ModulusFromGIsNeverOkAndNamesTheConfounding) {
  const auto j = FitJson("'" + kSlow + "' --hertz R=35mm,nu=0.3", 1);
  EXPECT_NE(j["status"], "ok");
  for (const char* k : {"mu", "G"}) {
    const auto& p = j["parameters"][k];
    EXPECT_FALSE(p.contains("ci95")) << k << ": " << p.dump();
    EXPECT_EQ(p["identifiable"], false) << k;
    ASSERT_TRUE(p.contains("range_along_null_direction")) << k;
    EXPECT_LE(p["range_along_null_direction"][0].get<double>(), p["value"].get<double>());
    EXPECT_GE(p["range_along_null_direction"][1].get<double>(), p["value"].get<double>());
  }
  EXPECT_TRUE(AnyWarningHas(j, "mu and G are confounded"));
  EXPECT_TRUE(AnyWarningHas(j, "eta sits at its bound"));
  EXPECT_TRUE(AnyWarningHas(j, "--hertz R=..,Estar="));
  EXPECT_FALSE(j["derived"]["stiffness0_Nm_per_rad"].contains("ci95"));
}

TEST(FitHertzCli, ModulusGivenReportsTheContactRadius) {
  const auto j = FitJson("'" + kSlow + "' --hertz R=35mm,Estar=5MPa");
  const auto& a = j["parameters"]["a"];
  EXPECT_EQ(a["status"], "derived");
  const double P = j["tests"][0]["P_N"]["mean"].get<double>();
  const double closed = std::pow(3 * P * 0.0175 / (4 * 5e6), 1.0 / 3);
  EXPECT_NEAR(a["value"].get<double>() / closed, 1, 1e-12);
  ASSERT_TRUE(a.contains("ci95")) << a.dump();
  EXPECT_LT(a["ci95"][0].get<double>(), closed);
  EXPECT_GT(a["ci95"][1].get<double>(), closed);
  const auto r = RunTwistfit("fit '" + kSlow + "' --hertz R=35mm,Estar=5MPa");
  EXPECT_NE(r.out.find("derived (Hertz)"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace twistfit
