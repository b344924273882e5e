// The parameter table (analysis/parameters.h). Protected: the engine's order (Layout::index[k]
// is mu, G, eta, a: a table in another order would give mu's bounds to G), the default bounds and
// units the README and torsion_fit.h document (mu [1e-3, 5], G [1e2, 1e11] Pa, eta [1e-6, 1e9]
// Pa.s, a [1e-5, 0.2] m; report units MPa and mm), exact names against engine names, and the
// message for an unknown name.
#include <gtest/gtest.h>

#include "twistfit/analysis/parameters.h"
#include "twistfit/common/error.h"

namespace twistfit::analysis {
namespace {

TEST(ParameterTable, OrderBoundsAndUnitsAreTheDocumentedOnes) {
  const char* names[] = {"mu", "G", "eta", "a"};
  const double lo[] = {1e-3, 1e2, 1e-6, 1e-5}, hi[] = {5, 1e11, 1e9, 0.2};
  const char* units[] = {"", "Pa", "Pa.s", "m"};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(kParameters[k].name, names[k]);
    EXPECT_EQ(static_cast<std::size_t>(kParameters[k].id), k);
    EXPECT_EQ(DefaultBounds(names[k]).lower, lo[k]) << names[k];
    EXPECT_EQ(DefaultBounds(names[k]).upper, hi[k]) << names[k];
    EXPECT_EQ(kParameters[k].unit, units[k]);
  }
  EXPECT_EQ(ParameterDimension("G"), Dimension::kPressure);
  EXPECT_EQ(ParameterDimension("a"), Dimension::kLength);
  EXPECT_EQ(Parameter(BaseParameter::kG).report_unit, "MPa");
  EXPECT_EQ(Parameter(BaseParameter::kG).report_factor * 3.42e6, 3.42);
  EXPECT_EQ(Parameter(BaseParameter::kA).report_factor * 5e-3, 5);
}

TEST(ParameterTable, NamesAndSettings) {
  EXPECT_EQ(FindParameter("G_2"), nullptr);
  EXPECT_EQ(BaseParameterOf("G_2"), &Parameter(BaseParameter::kG));
  EXPECT_EQ(BaseParameterOf("torque0_1"), nullptr);
  EXPECT_EQ(BaseParameterOf("torque_offset"), nullptr);
  TorsionFitOptions o;
  ParameterSettingOf(o, "eta").fixed = 1;
  EXPECT_EQ(o.eta.fixed, 1);
  EXPECT_EQ(&SettingOf(o, BaseParameter::kA), &o.a);
  try {
    ParameterDimension("nu");
    FAIL() << "no UsageError";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "unknown parameter \"nu\"; expected mu, G, eta or a");
  }
}

}  // namespace
}  // namespace twistfit::analysis
