#include "text.hpp"

#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rteb::sim {
namespace {

TEST(JsonText, NumbersAreFiniteOrNull) {
  EXPECT_EQ(JsonNumber(1.5), "1.5");
  EXPECT_EQ(JsonNumber(-0.000125), "-0.000125");
  EXPECT_EQ(JsonNumber(123456789.0), "1.23457e+08");
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(JsonNumber(-std::numeric_limits<double>::infinity()), "null");
}

TEST(JsonText, StringsEscapeQuotesBackslashesAndNewlines) {
  EXPECT_EQ(JsonString(""), "\"\"");
  EXPECT_EQ(JsonString("band feasible"), "\"band feasible\"");
  EXPECT_EQ(JsonString("say \"hi\""), "\"say \\\"hi\\\"\"");
  EXPECT_EQ(JsonString("C:\\maps"), "\"C:\\\\maps\"");
  EXPECT_EQ(JsonString("two\nlines"), "\"two\\nlines\"");
  EXPECT_EQ(JsonString("tab\there\r"), "\"tabhere\"");  // other control characters are dropped
}

TEST(SplitListTest, KeepsEmptyPartsSoThatCallersCanRejectThem) {
  EXPECT_EQ(SplitList("rteb,teb", ','), (std::vector<std::string>{"rteb", "teb"}));
  EXPECT_EQ(SplitList("rteb", ','), (std::vector<std::string>{"rteb"}));
  EXPECT_EQ(SplitList("a,,b", ','), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(SplitList("a,", ','), (std::vector<std::string>{"a", ""}));
  EXPECT_EQ(SplitList(",a", ','), (std::vector<std::string>{"", "a"}));
  EXPECT_TRUE(SplitList("", ',').empty());
}

}  // namespace
}  // namespace rteb::sim
