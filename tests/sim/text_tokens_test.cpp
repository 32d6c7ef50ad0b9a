// The shared text helpers of sim/text_tokens.hpp: the number parser every text field uses,
// and the word and list splitters.
#include "sim/text_tokens.hpp"

#include <gtest/gtest.h>

namespace evo::sim {
namespace {

TEST(ParseNumber, ReadsWholeDecimalNumbers) {
  EXPECT_EQ(parse_number("1.5"), 1.5);
  EXPECT_EQ(parse_number("-2e3"), -2000.0);
  EXPECT_EQ(parse_number("0"), 0.0);
  EXPECT_EQ(parse_number(".25"), 0.25);
}

TEST(ParseNumber, RejectsLeftoversEmptyTextAndNonFiniteValues) {
  for (const char* bad : {"", "1.5abc", "1 ", " 1", "+1", "abc", "1,5", "inf", "-inf", "nan", "1e999", "0x10"}) {
    EXPECT_FALSE(parse_number(bad).has_value()) << "'" << bad << "'";
  }
}

TEST(SplitOn, KeepsEmptyParts) {
  EXPECT_EQ(split_on("a,,b", ','), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(split_on("", ','), (std::vector<std::string>{""}));
}

TEST(SplitWords, SplitsOnSpacesTabsAndCarriageReturns) {
  EXPECT_EQ(split_words(" a\tb  c\r"), (std::vector<std::string>{"a", "b", "c"}));
}

}  // namespace
}  // namespace evo::sim
