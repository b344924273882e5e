// The fit's statuses and branch kinds as enums with one spelling table each (torsion_fit.h).
// Protected: the spellings of ../shared/docs/cli.md and the README's status table (a renamed
// enumerator or a changed spelling fails here before it changes the JSON), that every enumerator
// has a spelling, and that comparing a status with a spelling not in the table is an error rather
// than a silent `false` (a typo "okay" in a test or study would otherwise never match).
#include <gtest/gtest.h>

#include <stdexcept>

#include "twistfit/analysis/torsion_fit.h"

namespace twistfit::analysis {
namespace {

TEST(Statuses, SpellingsAreTheDocumentedOnes) {
  EXPECT_STREQ(ToString(TorsionStatus::kOk), "ok");
  EXPECT_STREQ(ToString(TorsionStatus::kPoorFit), "poor_fit");
  EXPECT_STREQ(ToString(TorsionStatus::kAtBound), "at_bound");
  EXPECT_STREQ(ToString(TorsionStatus::kNotIdentifiable), "not_identifiable");
  EXPECT_STREQ(ToString(TorsionStatus::kNotConverged), "not_converged");
  EXPECT_STREQ(ToString(TorsionStatus::kInconsistentData), "inconsistent_data");
  EXPECT_STREQ(ToString(TorsionStatus::kOutsideValidity), "outside_validity");
  for (const auto& n : kTorsionStatuses) EXPECT_EQ(ValueOf<TorsionStatus>(kTorsionStatuses, n.name), n.value);
  EXPECT_EQ(std::size(kTorsionStatuses), static_cast<std::size_t>(TorsionStatus::kInvalid) + 1);
}

TEST(Statuses, ComparingWithAnUnknownSpellingThrows) {
  EXPECT_TRUE(TorsionStatus::kOk == "ok");
  EXPECT_TRUE(TorsionStatus::kPoorFit != "ok");
  EXPECT_THROW((void)(TorsionStatus::kOk == "okay"), std::logic_error);
  TorsionFitResult r;
  EXPECT_FALSE(r.usable());  // a result nothing was solved for is not ok
}

}  // namespace
}  // namespace twistfit::analysis
