#include "handpose/model/hand_shape.h"

#include <gtest/gtest.h>

#include <string>

#include "handpose/core/error.h"
#include "handpose/model/hand_shape_file.h"
#include "handpose/model/scale_finger_lengths.h"
#include "handpose/model/thicken_hand_mesh.h"
#include "testing/libhand_model.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

TEST(HandShape, AppliesTheFingerLengthsAndThicknessButNotTheScale) {
  const HandModel& model = testing::DefaultHandModel();
  HandShape shape;
  shape.scale = 0.9;
  shape.finger_lengths.factor = {0.9, 1.0, 1.1, 1.05, 0.95};
  shape.thickness_offset_mm = 2;
  const HandModel shaped = ApplyHandShape(model, shape);
  const HandModel expected = ThickenHandMesh(ScaleFingerLengths(model, shape.finger_lengths), 2);
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose[coeff::kPositionZ] = 500;
  EXPECT_EQ(shaped.KeypointPositions(pose), expected.KeypointPositions(pose));
  EXPECT_TRUE(RestPositions(shaped.mesh()).isApprox(RestPositions(expected.mesh())));
  EXPECT_NE(shaped.KeypointPositions(pose), model.KeypointPositions(pose));
  // The default shape is the model itself.
  EXPECT_EQ(ApplyHandShape(model, HandShape{}).KeypointPositions(pose), model.KeypointPositions(pose));
  shape.scale = 5;
  EXPECT_THROW(ApplyHandShape(model, shape), Error);
}

TEST(HandShapeFile, WritesAndReadsTheSameShape) {
  testing::TempDir dir;
  HandShape shape;
  shape.scale = 0.93;
  shape.finger_lengths.factor = {0.95, 1, 1.02, 1.07, 0.98};
  shape.thickness_offset_mm = -1.5;
  WriteHandShapeFile(dir / "shape.json", shape);
  const HandShape read = ReadHandShapeFile(dir / "shape.json");
  EXPECT_EQ(read.scale, shape.scale);
  EXPECT_EQ(read.finger_lengths.factor, shape.finger_lengths.factor);
  EXPECT_EQ(read.thickness_offset_mm, shape.thickness_offset_mm);
  testing::WriteBytes(dir / "thin.json", R"({"scale": 1.1, "finger_lengths": [1, 1, 1, 1, 1]})");
  EXPECT_EQ(ReadHandShapeFile(dir / "thin.json").thickness_offset_mm, 0);
}

TEST(HandShapeFile, BadFilesNameTheFileAndTheField) {
  testing::TempDir dir;
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"", "is not valid JSON"},
      {"{\"scale\": 1", "is not valid JSON"},
      {"{\"scale\": NaN, \"finger_lengths\": [1,1,1,1,1]}", "is not valid JSON"},
      {"{\"scale\": 1e400, \"finger_lengths\": [1,1,1,1,1]}", "is not valid JSON"},
      {"[1, 2]", "a hand shape must be a JSON object"},
      {"{\"finger_lengths\": [1,1,1,1,1]}", "is not a hand shape"},
      {"{\"scale\": \"big\", \"finger_lengths\": [1,1,1,1,1]}", "is not a hand shape"},
      {"{\"scale\": 0, \"finger_lengths\": [1,1,1,1,1]}", "scale must lie in [0.25, 4]"},
      {"{\"scale\": 1e300, \"finger_lengths\": [1,1,1,1,1]}", "scale must lie in [0.25, 4]"},
      {"{\"scale\": 1, \"finger_lengths\": [1,1,1,1]}", "finger_lengths must hold 5 factors"},
      {"{\"scale\": 1, \"finger_lengths\": 1}", "finger_lengths must hold 5 factors"},
      {"{\"scale\": 1, \"finger_lengths\": [1,1,-1,1,1]}", "finger_lengths must lie in [0.5, 2]"},
      {"{\"scale\": 1, \"finger_lengths\": [1,1,1,1,1], \"thickness_offset_mm\": 10}", "thickness_offset_mm must lie"},
  };
  for (const Case& c : cases) {
    testing::WriteBytes(dir / "shape.json", c.text);
    try {
      ReadHandShapeFile(dir / "shape.json");
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind((dir / "shape.json").string() + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(c.expected), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  EXPECT_THROW(ReadHandShapeFile(dir / "missing.json"), Error);
}

}  // namespace
}  // namespace handpose
