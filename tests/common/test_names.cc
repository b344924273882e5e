// Protects common/names.h: NameOf/ValueOf are inverse on a table and reject what is not in it;
// JoinNames builds the lists of messages, ParseName's error lists the table; SplitList keeps every
// item, empty ones included.
#include <gtest/gtest.h>

#include <string_view>
#include <vector>

#include "twistfit/common/names.h"

namespace twistfit {
namespace {

enum class Colour { kRed, kGreen, kBlue, kUnlisted };
constexpr Named<Colour> kColours[] = {{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}};

TEST(Names, RoundTripAndRejection) {
  for (const auto& c : kColours) {
    EXPECT_EQ(NameOf<Colour>(kColours, c.value), c.name);
    EXPECT_EQ(ValueOf<Colour>(kColours, c.name), c.value);
  }
  EXPECT_EQ(NameOf<Colour>(kColours, Colour::kUnlisted), "?");
  EXPECT_FALSE(ValueOf<Colour>(kColours, "Red").has_value());  // case-sensitive
  EXPECT_FALSE(ValueOf<Colour>(kColours, "").has_value());
  EXPECT_FALSE(ValueOf<Colour>(kColours, "red ").has_value());
}

TEST(Names, JoinForMessagesAndHelp) {
  EXPECT_EQ(JoinNames<Colour>(kColours, ", ", " or "), "red, green or blue");
  EXPECT_EQ(JoinNames<Colour>(kColours, "|"), "red|green|blue");
  constexpr Named<Colour> one[] = {{Colour::kRed, "red"}};
  EXPECT_EQ(JoinNames<Colour>(one, ", ", " or "), "red");
}

TEST(Names, ParseNameOrAUsageErrorListingTheTable) {
  EXPECT_EQ(ParseName<Colour>(kColours, "green", "colour"), Colour::kGreen);
  try {
    ParseName<Colour>(kColours, "Green", "colour");
    ADD_FAILURE() << "no UsageError";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--colour: expected red, green or blue, found \"Green\"");
  }
}

TEST(Names, SplitListKeepsEveryItem) {
  using V = std::vector<std::string_view>;
  EXPECT_EQ(SplitList("mu,G,eta"), (V{"mu", "G", "eta"}));
  EXPECT_EQ(SplitList("a,,b,"), (V{"a", "", "b", ""}));
  EXPECT_EQ(SplitList(""), (V{""}));
  EXPECT_EQ(SplitList("R=35mm;Estar=5MPa", ';'), (V{"R=35mm", "Estar=5MPa"}));
}

}  // namespace
}  // namespace twistfit
