#include "rteb/core/result.hpp"

#include <gtest/gtest.h>

namespace rteb {
namespace {

TEST(Result, OkAndError) {
  const Result<int> ok = Result<int>::Ok(3);
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.value(), 3);
  EXPECT_TRUE(ok.error().empty());
  const Result<int> bad = Result<int>::Error("broken");
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.error(), "broken");
  EXPECT_THROW(bad.value(), std::logic_error);
  EXPECT_TRUE(Status::Ok().ok());
  EXPECT_EQ(Status::Error("x").message(), "x");
}

}  // namespace
}  // namespace rteb
