#include "core/common/expected.h"

#include <gtest/gtest.h>

using namespace prismcad;

static Expected<int> parse_positive(int v) {
  if (v <= 0) return Error(ErrorKind::InvalidValue, "value " + std::to_string(v) + " is not positive");
  return v;
}

TEST(Expected, HoldsValueOrError) {
  auto ok = parse_positive(3);
  ASSERT_TRUE(ok);
  EXPECT_EQ(*ok, 3);
  auto bad = parse_positive(-1);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().kind, ErrorKind::InvalidValue);
  EXPECT_EQ(bad.error().message, "value -1 is not positive");
  EXPECT_EQ(bad.error().context("x.npy").message, "x.npy: value -1 is not positive");
}

TEST(Expected, VoidStatus) {
  Status ok;
  EXPECT_TRUE(ok);
  Status bad = Error(ErrorKind::Io, "nope");
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "nope");
}
