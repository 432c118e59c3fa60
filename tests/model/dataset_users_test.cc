#include "handpose/model/dataset_users.h"

#include <gtest/gtest.h>

#include <string>

#include "handpose/core/error.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

const char* kTwoUsers = R"({"frames": 6, "users": [
  {"first_frame": 1, "last_frame": 3, "scale": 0.93, "finger_lengths": [0.95, 1, 1.02, 1.07, 0.98], "thickness_offset_mm": 1.5},
  {"first_frame": 4, "last_frame": 6, "scale": 1.08, "finger_lengths": [1, 1, 1, 1, 1]}]})";

TEST(DatasetUsers, ReadsEachUsersFramesAndShape) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "manifest.json", kTwoUsers);
  const std::vector<DatasetUser> users = ReadDatasetUsers(dir / "manifest.json");
  ASSERT_EQ(users.size(), 2u);
  EXPECT_EQ(users[0].first_frame, 1);
  EXPECT_EQ(users[0].last_frame, 3);
  EXPECT_DOUBLE_EQ(users[0].shape.scale, 0.93);
  EXPECT_DOUBLE_EQ(users[0].shape.finger_lengths.factor[3], 1.07);
  EXPECT_DOUBLE_EQ(users[0].shape.thickness_offset_mm, 1.5);
  EXPECT_EQ(users[1].first_frame, 4);
  EXPECT_DOUBLE_EQ(users[1].shape.thickness_offset_mm, 0);
  testing::WriteBytes(dir / "none.json", R"({"frames": 6})");
  EXPECT_TRUE(ReadDatasetUsers(dir / "none.json").empty());
}

TEST(DatasetUsers, BadManifestsNameTheFileAndTheUser) {
  testing::TempDir dir;
  const std::string user2 = R"({"first_frame": 4, "last_frame": 6, "scale": 1, "finger_lengths": [1, 1, 1, 1, 1]})";
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"{\"users\": [", "is not valid JSON"},
      {"{\"users\": 3}", "'users' is not an array"},
      {"{\"users\": [{\"first_frame\": 1}]}", "user 1 is malformed"},
      {"{\"users\": [{\"first_frame\": 0, \"last_frame\": 3, \"scale\": 1, \"finger_lengths\": [1,1,1,1,1]}]}", "user 1: frames 0-3"},
      {"{\"users\": [{\"first_frame\": 1, \"last_frame\": 3, \"scale\": 0, \"finger_lengths\": [1,1,1,1,1]}]}", "user 1: scale must lie"},
      {"{\"users\": [{\"first_frame\": 1, \"last_frame\": 3, \"scale\": 1, \"finger_lengths\": [1,1,1,1]}]}", "user 1: finger_lengths must hold 5"},
      {"{\"users\": [{\"first_frame\": 1, \"last_frame\": 3, \"scale\": 1, \"finger_lengths\": [1,1,9,1,1]}]}", "user 1: finger_lengths must lie in [0.5, 2]"},
      {"{\"users\": [{\"first_frame\": 1, \"last_frame\": 3, \"scale\": 1, \"finger_lengths\": [1,1,1,1,1], \"thickness_offset_mm\": 1e9}]}",
       "user 1: thickness_offset_mm must lie"},
      {"{\"users\": [{\"first_frame\": 1, \"last_frame\": 5, \"scale\": 1, \"finger_lengths\": [1,1,1,1,1]}, " + user2 + "]}",
       "user 2 starts before user 1 ends"},
  };
  for (const Case& c : cases) {
    testing::WriteBytes(dir / "manifest.json", c.text);
    try {
      ReadDatasetUsers(dir / "manifest.json");
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("manifest.json: "), std::string::npos) << message;
      EXPECT_NE(message.find(c.expected), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace handpose
