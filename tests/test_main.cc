#include <glog/logging.h>
#include <gtest/gtest.h>

#include "tests/test_util.h"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  // Owned by gtest once appended.
  testing::UnitTest::GetInstance()->listeners().Append(
      roughlabel::testing_util::NewTempDirCleaner());
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 2;
  google::InitGoogleLogging(argv[0]);
  return RUN_ALL_TESTS();
}
