#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "handpose/core/camera_file.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/file_io.h"
#include "synthetic_rig.h"
#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

int CountLines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

// A tiny dataset, made once for the suite: 2 static frames of cameras 1-3 of synth's rig at 320x240,
// its camera file and the true rig.
class CalibrateTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    truth_ = new std::vector<Camera>();
    const CameraIntrinsics k = testing::ScaledNyuIntrinsics(320, 240);
    const Scene scene = testing::CalibrationScene(11);
    for (int camera = 1; camera <= 3; ++camera) {
      truth_->push_back(testing::RigCamera(k, camera));
      for (int frame = 1; frame <= 2; ++frame) {
        WriteDepthPng(*dir_ / DatasetFrameFileName(FrameKind::kDepth, camera, frame),
                      testing::RenderSensorDepth(scene, truth_->back(), 11, static_cast<std::uint64_t>(camera * 10 + frame)),
                      DepthPngEncoding::kNyuPacked);
      }
    }
    Camera intrinsics_only = (*truth_)[0];
    intrinsics_only.name = "small";
    WriteCameraFile(*dir_ / "small.json", intrinsics_only);
    std::vector<Camera> init = *truth_;
    init[1].camera_to_reference = testing::PerturbPose((*truth_)[1].camera_to_reference, 4, 40, 1);
    init[2].camera_to_reference = testing::PerturbPose((*truth_)[2].camera_to_reference, 4, 40, 2);
    WriteCameraRigFile(*dir_ / "init.json", init);
  }

  std::string Common() const {
    return "--data " + dir_->path().string() + " --camera " + (*dir_ / "small.json").string() + " --stride 2";
  }

  void ExpectOneLineError(const testing::CommandResult& result, const std::string& what) {
    EXPECT_EQ(result.exit_code, 1) << result.stderr_text;
    EXPECT_EQ(CountLines(result.stderr_text), 1) << result.stderr_text;
    EXPECT_EQ(result.stderr_text.rfind("calibrate: error: ", 0), 0u) << result.stderr_text;
    EXPECT_NE(result.stderr_text.find(what), std::string::npos) << result.stderr_text;
  }

  static void TearDownTestSuite() {
    delete dir_;
    delete truth_;
  }

  static testing::TempDir* dir_;
  static std::vector<Camera>* truth_;
};

testing::TempDir* CalibrateTool::dir_ = nullptr;
std::vector<Camera>* CalibrateTool::truth_ = nullptr;

TEST_F(CalibrateTool, HelpListsTheOptions) {
  const auto result = RunTool("calibrate", "--help");
  EXPECT_EQ(result.exit_code, 0);
  for (const char* option : {"--data", "--init", "--pivot", "--frames", "--report"}) {
    EXPECT_NE(result.stdout_text.find(option), std::string::npos) << option;
  }
}

TEST_F(CalibrateTool, RefinesAnInitialRigAndWritesRigAndReport) {
  const auto result = RunTool("calibrate", Common() + " --frames 1,2 --init " + (*dir_ / "init.json").string() +
                                               " --out " + (*dir_ / "cameras.json").string() + " --report " +
                                               (*dir_ / "report.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::vector<Camera> rig = ReadCameraRigFile(*dir_ / "cameras.json");
  ASSERT_EQ(rig.size(), 3u);
  EXPECT_TRUE(rig[0].camera_to_reference.isApprox(Eigen::Isometry3d::Identity()));
  for (int k = 1; k <= 2; ++k) {
    const auto& found = rig[static_cast<std::size_t>(k)].camera_to_reference;
    const auto& truth = (*truth_)[static_cast<std::size_t>(k)].camera_to_reference;
    // 320x240 images quantise depth twice as coarsely as the library test's 640x480: a looser figure.
    EXPECT_LT(testing::RotationErrorDegrees(found, truth), 0.5) << "camera " << k + 1;
    EXPECT_LT(testing::TranslationErrorMm(found, truth), 10.0) << "camera " << k + 1;
    EXPECT_EQ(rig[static_cast<std::size_t>(k)].intrinsics.width, 320);
  }
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(*dir_ / "report.json"));
  EXPECT_EQ(report["format"], "handpose-calibration");
  EXPECT_EQ(report["frames"], nlohmann::json({1, 2}));
  ASSERT_EQ(report["cameras"].size(), 2u);
  EXPECT_EQ(report["cameras"][0]["camera"], 2);
  EXPECT_EQ(report["cameras"][1]["start"], "init");
  EXPECT_NEAR(report["cameras"][0]["rotation_change_degrees"].get<double>(), 4, 0.75);
  EXPECT_GT(report["cameras"][0]["inlier_fraction"].get<double>(), 0.3);
  EXPECT_GT(report["cameras"][0]["rms_mm"].get<double>(), 0);
  EXPECT_GT(report["cameras"][0]["iterations"].get<int>(), 1);
}

TEST_F(CalibrateTool, PresetStartForTwoCameras) {
  const auto result = RunTool("calibrate", Common() + " --cameras 2 --pivot 700 --out " + (*dir_ / "cameras.json").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::vector<Camera> rig = ReadCameraRigFile(*dir_ / "cameras.json");
  ASSERT_EQ(rig.size(), 2u);
  EXPECT_LT(testing::RotationErrorDegrees(rig[1].camera_to_reference, (*truth_)[1].camera_to_reference), 0.5);
  EXPECT_LT(testing::TranslationErrorMm(rig[1].camera_to_reference, (*truth_)[1].camera_to_reference), 10.0);
}

TEST_F(CalibrateTool, BadInputIsOneLineNamingTheFile) {
  const std::string out = " --out " + (*dir_ / "not_written.json").string();
  ExpectOneLineError(RunTool("calibrate", Common() + " --frames 1,5 --pivot 700" + out), "depth_1_0000005.png: missing depth frame");
  // The frames are 320x240, the NYU camera's 640x480.
  ExpectOneLineError(RunTool("calibrate", "--data " + dir_->path().string() + " --camera nyu --pivot 700" + out),
                     "depth_1_0000001.png");
  std::vector<Camera> one = {(*truth_)[0]};
  WriteCameraRigFile(*dir_ / "one.json", one);
  ExpectOneLineError(RunTool("calibrate", Common() + " --init " + (*dir_ / "one.json").string() + out),
                     "one.json: holds 1 camera(s); camera 2 is missing");
  testing::WriteBytes(*dir_ / "damaged.json", "{\"cameras\": [");
  ExpectOneLineError(RunTool("calibrate", Common() + " --init " + (*dir_ / "damaged.json").string() + out), "damaged.json");
  EXPECT_FALSE(std::filesystem::exists(*dir_ / "not_written.json"));
  EXPECT_NE(RunTool("calibrate", Common() + " --cameras 4" + out).exit_code, 0);
}

}  // namespace
}  // namespace handpose
