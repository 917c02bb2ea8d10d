#include "roughlabel/io/session_list.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "roughlabel/io/files.h"
#include "tests/test_util.h"

namespace roughlabel::io {
namespace {

const char* kList = R"(rig: rigs/husky.yaml
sessions:
  - {name: run_002, bag: bags/run_002.bag, rig: rigs/husky_after_remount.yaml}
  - {name: run_001, bag: bags/run_001.bag}
  - {name: run_003, bag: /data/run_003.bag, calibrate: false}
)";

// The error message of parsing `text`, "" when it parses.
std::string Error(const std::string& text) {
  const auto r = ParseSessionList(text, "sessions.yaml", "/work");
  return r.ok() ? std::string() : r.status().message();
}

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(SessionList, ParsesTheIssueExampleSortedWithPathsResolved) {
  const auto r = ParseSessionList(kList, "sessions.yaml", "/work/logs");
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->size(), 3u);
  const auto& s = *r;
  EXPECT_EQ(s[0].name, "run_001");
  EXPECT_EQ(s[0].bag_path, "/work/logs/bags/run_001.bag");
  EXPECT_EQ(s[0].rig_path, "/work/logs/rigs/husky.yaml");  // the top-level default
  EXPECT_TRUE(s[0].calibrate);
  EXPECT_EQ(s[1].name, "run_002");
  EXPECT_EQ(s[1].rig_path, "/work/logs/rigs/husky_after_remount.yaml");
  EXPECT_EQ(s[2].name, "run_003");
  EXPECT_EQ(s[2].bag_path, "/data/run_003.bag");  // absolute: kept
  EXPECT_FALSE(s[2].calibrate);
}

TEST(SessionList, BlockStyleAndNoBaseDirKeepPathsRelative) {
  const auto r = ParseSessionList(
      "sessions:\n  - name: a\n    bag: ./x/a.bag\n    rig: ../r.yaml\n    calibrate: true\n",
      "s.yaml", "");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ((*r)[0].bag_path, "./x/a.bag");
  EXPECT_EQ((*r)[0].rig_path, "../r.yaml");
  const auto in_dir = ParseSessionList("sessions:\n  - {name: a, bag: ./x/a.bag, rig: ../r.yaml}",
                                       "s.yaml", "logs/2024");
  ASSERT_TRUE(in_dir.ok()) << in_dir.status().message();
  EXPECT_EQ((*in_dir)[0].bag_path, "logs/2024/x/a.bag");
  EXPECT_EQ((*in_dir)[0].rig_path, "logs/r.yaml");
}

TEST(SessionList, ReadResolvesAgainstTheFilesFolderAndNeedsNoBags) {
  const std::string dir = testing_util::MakeTempDir("session_list");
  ASSERT_TRUE(MakeDirectories(dir + "/cfg").ok());
  ASSERT_TRUE(WriteFileAtomic(dir + "/cfg/sessions.yaml", kList).ok());
  const auto r = ReadSessionList(dir + "/cfg/sessions.yaml");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ((*r)[0].bag_path, dir + "/cfg/bags/run_001.bag");  // which does not exist
  EXPECT_FALSE(FileExists((*r)[0].bag_path));
  const auto missing = ReadSessionList(dir + "/nope.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_TRUE(Contains(missing.status().message(), "nope.yaml"));
}

TEST(SessionList, TrajectoryIsResolvedAndOptional) {
  const auto r = ParseSessionList(
      "rig: r.yaml\nsessions:\n  - {name: a, bag: a.bag, trajectory: t/a.csv}\n"
      "  - {name: b, bag: b.bag}\n  - {name: c, bag: c.bag, trajectory: /abs/c.csv}\n",
      "sessions.yaml", "/base");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ((*r)[0].trajectory_path, "/base/t/a.csv");
  EXPECT_EQ((*r)[1].trajectory_path, "");
  EXPECT_EQ((*r)[2].trajectory_path, "/abs/c.csv");
  const auto bad = ParseSessionList(
      "rig: r\nsessions:\n  - {name: a, bag: a.bag, trajectory: [x]}\n", "sessions.yaml", "/base");
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(Contains(bad.status().message(), "`trajectory`")) << bad.status().message();
}

TEST(SessionList, UnknownKeysNameFileSessionAndKey) {
  const std::string e =
      Error("rig: r.yaml\nsessions:\n  - {name: a, bag: a.bag}\n  - {name: b, bga: b.bag}\n");
  EXPECT_TRUE(Contains(e, "sessions.yaml: line 4: session 2 (`b`): unknown key `bga`")) << e;
  EXPECT_TRUE(Contains(e, "allowed: bag, calibrate, name, rig")) << e;
  const std::string top = Error("rigs: r.yaml\nsessions:\n  - {name: a, bag: a.bag}\n");
  EXPECT_TRUE(Contains(top, "line 1: unknown top-level key `rigs`")) << top;
}

TEST(SessionList, MissingOrEmptyNameBagAndRigAreRefused) {
  EXPECT_TRUE(
      Contains(Error("rig: r\nsessions:\n  - {bag: a.bag}\n"), "session 1: missing key `name`"));
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - {name: '', bag: a.bag}\n"),
                       "`name` must be a folder name like run_001, not an empty string"));
  EXPECT_TRUE(
      Contains(Error("rig: r\nsessions:\n  - {name: a}\n"), "session 1 (`a`): missing key `bag`"));
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - {name: a, bag: }\n"),
                       "session 1 (`a`): `bag` must be a file path, not an empty value"));
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - {name: a, bag: [x]}\n"),
                       "`bag` must be a file path, not a list"));
  const std::string no_rig = Error(
      "sessions:\n  - {name: a, bag: a.bag, rig: r}\n"
      "  - {name: b, bag: b.bag}\n");
  EXPECT_TRUE(Contains(no_rig, "line 3: session 2 (`b`): no `rig`")) << no_rig;
  EXPECT_TRUE(Contains(Error("rig: ''\nsessions:\n  - {name: a, bag: a.bag}\n"),
                       "line 1: `rig` must be a file path, not an empty string"));
}

TEST(SessionList, DuplicateNamesAreRefusedIgnoringCase) {
  const std::string e = Error(
      "rig: r\nsessions:\n  - {name: run_1, bag: a.bag}\n  - {name: x, bag: x.bag}\n"
      "  - {name: RUN_1, bag: b.bag}\n");
  EXPECT_TRUE(Contains(e, "line 5: session 3 (`RUN_1`): `name` repeats session 1 (`run_1`")) << e;
}

TEST(SessionList, UnsafeAndReservedNamesAreRefused) {
  for (const char* name : {"a/b", "..", ".hidden", "run 1", "dataset", "Dataset", "batch_report",
                           "BATCH_x", "r\\u00e9"}) {
    const std::string e =
        Error(std::string("rig: r\nsessions:\n  - {name: \"") + name + "\", bag: a.bag}\n");
    EXPECT_TRUE(Contains(e, "line 3: session 1: `name` '")) << name << ": " << e;
  }
  const std::string long_name(kMaxSessionNameChars + 1, 'a');
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - {name: " + long_name + ", bag: a.bag}\n"),
                       "101 characters, more than 100"));
}

TEST(SessionList, CheckSessionNameAcceptsSafeNames) {
  for (const char* name :
       {"run_001", "a", "2024-05-01.run.3", "datasets", "batch", "my_batch_1", "a..b", "-x"}) {
    EXPECT_TRUE(CheckSessionName(name).ok()) << name << ": " << CheckSessionName(name).message();
  }
  EXPECT_TRUE(CheckSessionName(std::string(kMaxSessionNameChars, 'z')).ok());
  EXPECT_FALSE(CheckSessionName("").ok());
}

TEST(SessionList, CalibrateMustBeABool) {
  const auto yes =
      ParseSessionList("rig: r\nsessions:\n  - {name: a, bag: a.bag, calibrate: no}", "s.yaml", "");
  ASSERT_TRUE(yes.ok()) << yes.status().message();
  EXPECT_FALSE((*yes)[0].calibrate);
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - {name: a, bag: a.bag, calibrate: 0}\n"),
                       "session 1 (`a`): `calibrate` must be true or false, not '0'"));
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - {name: a, bag: a.bag, calibrate: [1]}\n"),
                       "`calibrate` must be true or false, not a list"));
}

TEST(SessionList, SkipIsAOneLineReason) {
  const auto r = ParseSessionList(
      "rig: r\nsessions:\n  - {name: a, bag: a.bag, skip: IMU cable loose}\n"
      "  - {name: b, bag: b.bag}\n",
      "s.yaml", "");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ((*r)[0].skip_reason, "IMU cable loose");
  EXPECT_EQ((*r)[1].skip_reason, "");
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - {name: a, bag: a.bag, skip: \"\"}\n"),
                       "session 1 (`a`): `skip` must be a one-line reason"));
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - {name: a, bag: a.bag, skip: [x]}\n"),
                       "`skip` must be a one-line reason"));
}

TEST(SessionList, EmptyListsAndWrongShapesAreRefused) {
  for (const char* text : {"rig: r\nsessions: []\n", "rig: r\nsessions:\n", "rig: r\n"}) {
    EXPECT_TRUE(Contains(Error(text), "sessions.yaml: no sessions")) << text;
  }
  EXPECT_TRUE(Contains(Error("rig: r\nsessions: {name: a, bag: a.bag}\n"),
                       "line 2: `sessions` must be a list"));
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - run_001.bag\n"),
                       "line 3: session 1 must be a mapping"));
  EXPECT_TRUE(
      Contains(Error("- a\n- b\n"), "sessions.yaml: a session list must be a YAML mapping"));
  EXPECT_TRUE(Contains(Error(""), "must be a YAML mapping"));
  EXPECT_TRUE(Contains(Error("sessions: [{name: a, bag: 'x}\n"), "sessions.yaml: not valid YAML"));
  EXPECT_TRUE(Contains(Error("rig: r\nsessions:\n  - {name: a, bag: a.bag, bag: b.bag}\n"),
                       "appears twice"));
  EXPECT_TRUE(
      Contains(Error("rig: r\nsessions:\n  - {name: a, bag: \"a\\0b\"}\n"), "NUL character"));
}

TEST(SessionList, AliasBombIsRefusedNotWalked) {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 8; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    text += "]\n";
  }
  EXPECT_TRUE(Contains(Error(text), "more than 100000 YAML nodes"));
}

class SessionGlob : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_util::MakeTempDir("session_glob");
    for (const char* f : {"bags/run_b.bag", "bags/run_a.bag", "bags/notes.txt", "other/run_a.bag",
                          "odd/my run.bag", "odd2/.bag"}) {
      const std::string path = dir_ + "/" + f;
      ASSERT_TRUE(MakeDirectories(path.substr(0, path.rfind('/'))).ok());
      ASSERT_TRUE(WriteFileAtomic(path, "x").ok());
    }
    ASSERT_TRUE(MakeDirectories(dir_ + "/dirs/folder.bag").ok());
  }
  std::string dir_;
};

TEST_F(SessionGlob, NamesFromStemsSortedWithTheRig) {
  const auto r = SessionsFromGlob(dir_ + "/bags/*.bag", "rig.yaml");
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[0].name, "run_a");
  EXPECT_EQ((*r)[0].bag_path, dir_ + "/bags/run_a.bag");
  EXPECT_EQ((*r)[0].rig_path, "rig.yaml");
  EXPECT_TRUE((*r)[0].calibrate);
  EXPECT_EQ((*r)[1].name, "run_b");
}

TEST_F(SessionGlob, BadMatchesAreRefusedNamingThePattern) {
  const std::string none = SessionsFromGlob(dir_ + "/bags/*.bagx", "r").status().message();
  EXPECT_TRUE(Contains(none, "--bags '" + dir_ + "/bags/*.bagx' matches no file")) << none;
  const std::string dup = SessionsFromGlob(dir_ + "/*/run_a.bag", "r").status().message();
  EXPECT_TRUE(Contains(dup, "give the same session name `run_a`")) << dup;
  EXPECT_TRUE(Contains(dup, dir_ + "/bags/run_a.bag and " + dir_ + "/other/run_a.bag")) << dup;
  EXPECT_TRUE(Contains(SessionsFromGlob(dir_ + "/odd/*.bag", "r").status().message(),
                       "'my run' is not a safe folder name"));
  EXPECT_TRUE(
      Contains(SessionsFromGlob(dir_ + "/odd2/.bag", "r").status().message(), "starts with '.'"));
  EXPECT_TRUE(
      Contains(SessionsFromGlob(dir_ + "/dirs/*", "r").status().message(), "matches the folder"));
  EXPECT_TRUE(Contains(SessionsFromGlob(dir_ + "/bags/*.bag", "").status().message(),
                       "no rig; give --rig"));
  EXPECT_TRUE(Contains(SessionsFromGlob("", "r").status().message(), "the pattern is empty"));
}

}  // namespace
}  // namespace roughlabel::io
