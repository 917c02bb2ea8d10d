#include "roughlabel/core/status.h"

#include <gtest/gtest.h>

namespace roughlabel {
namespace {

StatusOr<int> Half(int x) {
  if (x % 2 != 0) return Status::Error("odd number " + std::to_string(x));
  return x / 2;
}

StatusOr<int> Quarter(int x) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const int half, Half(x));
  ROUGHLABEL_ASSIGN_OR_RETURN(const int quarter, Half(half));
  return quarter;
}

TEST(Status, OkAndError) {
  EXPECT_TRUE(Status::Ok().ok());
  const Status error = Status::Error("bad").WithContext("reading x.yaml");
  EXPECT_FALSE(error.ok());
  EXPECT_EQ(error.message(), "reading x.yaml: bad");
  EXPECT_TRUE(Status::Ok().WithContext("ignored").ok());
}

TEST(StatusOr, PropagatesErrors) {
  EXPECT_EQ(Quarter(8).value(), 2);
  EXPECT_FALSE(Quarter(6).ok());
  EXPECT_EQ(Quarter(6).status().message(), "odd number 3");
}

}  // namespace
}  // namespace roughlabel
