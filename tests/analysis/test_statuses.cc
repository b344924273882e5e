// The fit's statuses and branch kinds as enums with one spelling table each (torsion_fit.h).
// Protected: the spellings of ../shared/docs/cli.md and the README's status table (a renamed
// enumerator or a changed spelling fails here before it changes the JSON), that every enumerator
// has a spelling, and that comparing a status with a spelling not in the table is an error rather
// than a silent `false` (a typo "okay" in a test or study would otherwise never match).
#include <gtest/gtest.h>

#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "twistfit/analysis/torsion_fit.h"
#include "twistfit/fit/least_squares.h"

namespace twistfit {
namespace {

// Every enumerator of `table` has the spelling `expected` gives it, in the table's order.
template <class E>
void ExpectSpellings(std::span<const Named<E>> table, std::initializer_list<std::pair<E, std::string_view>> expected) {
  ASSERT_EQ(table.size(), expected.size());
  std::size_t k = 0;
  for (const auto& [value, name] : expected) {
    EXPECT_EQ(table[k].value, value) << name;
    EXPECT_EQ(NameOf<E>(table, value), name);
    ++k;
  }
}

}  // namespace
}  // namespace twistfit

namespace twistfit::analysis {
namespace {

TEST(Statuses, SpellingsAreTheDocumentedOnes) {
  using S = TorsionStatus;
  ExpectSpellings<S>(kTorsionStatuses, {{S::kOk, "ok"}, {S::kPoorFit, "poor_fit"}, {S::kAtBound, "at_bound"},
                                        {S::kNotIdentifiable, "not_identifiable"}, {S::kNotConverged, "not_converged"},
                                        {S::kInconsistentData, "inconsistent_data"}, {S::kOutsideValidity, "outside_validity"},
                                        {S::kEvaluationFailed, "evaluation_failed"}, {S::kInvalid, "invalid"}});
  EXPECT_STREQ(ToString(S::kPoorFit), "poor_fit");
}

TEST(Statuses, ComparingWithAnUnknownSpellingThrows) {
  EXPECT_TRUE(TorsionStatus::kOk == "ok");
  EXPECT_TRUE(TorsionStatus::kPoorFit != "ok");
  EXPECT_THROW((void)(TorsionStatus::kOk == "okay"), std::logic_error);
  TorsionFitResult r;
  EXPECT_FALSE(r.usable());  // a result nothing was solved for is not ok
}

TEST(BranchKinds, SpellingsAndCheckedComparison) {
  ExpectSpellings<BranchKind>(kBranchKinds, {{BranchKind::kVirgin, "virgin"}, {BranchKind::kMasing, "masing"}});
  EXPECT_TRUE(BranchKind::kMasing == "masing");
  EXPECT_FALSE(BranchKind::kMasing == "virgin");
  EXPECT_THROW((void)(BranchKind::kVirgin == "loading"), std::logic_error);  // a BranchMode, not a kind
}

}  // namespace
}  // namespace twistfit::analysis

namespace twistfit::fit {
namespace {

// The AR(1) corrections (fit/least_squares.h): the JSON `residuals.correction` spellings.
TEST(Corrections, SpellingsAndCheckedComparison) {
  ExpectSpellings<Correction>(kCorrections, {{Correction::kNone, "none"},
                                             {Correction::kEffectiveSampleSize, "effective_sample_size"},
                                             {Correction::kBlockBootstrap, "block_bootstrap"}});
  EXPECT_STREQ(ToString(Correction::kBlockBootstrap), "block_bootstrap");
  EXPECT_TRUE(Correction::kNone == "none");
  EXPECT_THROW((void)(Correction::kNone == "ar1"), std::logic_error);
}

}  // namespace
}  // namespace twistfit::fit
