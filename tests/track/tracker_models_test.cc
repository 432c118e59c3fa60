// The models a tracker runs with: loaded from explicit paths or found where the shipped ones live
// (core/find_model_file.h), with clear errors, and the shipped ones tracking NYU's test frame 1.
#include "handpose/track/tracker_models.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "handpose/convnet/make_convnet_model.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/find_model_file.h"
#include "handpose/eval/load_joint_file.h"
#include "handpose/track/hand_tracker.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

void WriteSmallModels(const testing::TempDir& dir) {
  DecisionTree tree;
  tree.nodes.resize(1);
  tree.nodes[0].hand_probability = 1.0f;
  WriteForestFile(dir / "forest.bin", DecisionForest({tree}), nlohmann::json::object());
  ConvNetModel network = MakeUntrainedConvNetModel(SmallArchitecture(), 14);
  network.parameters = InitializeParameters<float>(network.architecture, 7);
  WriteConvNetFile(dir / "convnet.bin", network, WeightPrecision::kInt8);
}

TEST(TrackerModels, ExplicitPathsAndTheModelFolder) {
  testing::TempDir dir;
  WriteSmallModels(dir);
  TrackerModelPaths paths;
  paths.forest = (dir / "forest.bin").string();
  paths.convnet = (dir / "convnet.bin").string();
  const TrackerModels models = LoadTrackerModels(paths);
  EXPECT_EQ(models.forest.trees().size(), 1u);
  EXPECT_EQ(models.convnet.architecture.heatmaps, 14);
  EXPECT_EQ(models.convnet.stored_fc_precision, WeightPrecision::kInt8);
  EXPECT_EQ(models.hand_path, DefaultHandModelPath());
  // The same folder through HANDPOSE_MODEL_DIR.
  setenv("HANDPOSE_MODEL_DIR", dir.path().c_str(), 1);
  const TrackerModels found = LoadTrackerModels();
  EXPECT_EQ(found.forest_path, dir / "forest.bin");
  EXPECT_EQ(found.convnet_path, dir / "convnet.bin");
  std::filesystem::remove(dir / "convnet.bin");
  try {
    LoadTrackerModels();
    ADD_FAILURE() << "expected an error for the missing ConvNet";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no ConvNet model: HANDPOSE_MODEL_DIR="), std::string::npos) << e.what();
  }
  unsetenv("HANDPOSE_MODEL_DIR");
  // A damaged model names its file.
  WriteSmallModels(dir);
  testing::WriteBytes(dir / "broken.bin", "handpose forest 1\n{}\n");
  paths.forest = (dir / "broken.bin").string();
  try {
    LoadTrackerModels(paths);
    ADD_FAILURE() << "expected an error for the damaged forest";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.bin"), std::string::npos) << e.what();
  }
}

// The shipped models on a real frame: NYU's test frame 1, one cold frame, against its label.
TEST(TrackerModels, TheShippedModelsTrackNyuFrameOne) {
  const auto depth_file = testing::SharedDataFile("nyu/depth_1_0000001.png");
  const auto label_file = testing::SharedDataFile("nyu/nyu_test_groundtruth_label_0001-2000.txt");
  if (!depth_file || !label_file) GTEST_SKIP() << testing::MissingSharedData("nyu/depth_1_0000001.png and its labels");
  const std::filesystem::path shipped = testing::SourceDir() / "data" / "models";
  if (!std::filesystem::exists(shipped / kDefaultForestFile) || !std::filesystem::exists(shipped / kDefaultConvNetFile)) {
    GTEST_SKIP() << "data/models does not hold the shipped forest.bin and convnet.bin";
  }
  TrackerModelPaths paths;
  paths.forest = (shipped / kDefaultForestFile).string();
  paths.convnet = (shipped / kDefaultConvNetFile).string();
  const TrackerModels models = LoadTrackerModels(paths);
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  HandTracker tracker(models.forest, models.convnet, models.hand, camera);
  const TrackedFrame& frame = tracker.Track(ReadDepthPng(*depth_file, camera), 1);
  ASSERT_TRUE(frame.hand_found) << frame.note;
  const JointFrame truth = LoadJointFile(*label_file).uvd.front();
  ASSERT_EQ(frame.record.keypoints.size(), 14u);
  double error_px = 0;
  for (int k = 0; k < 14; ++k) {
    error_px += (frame.record.keypoints[static_cast<std::size_t>(k)].uvd.head<2>() - truth.row(k).head<2>().transpose()).norm();
  }
  error_px /= 14;
  // docs/results.md, "The shipped models": 5.8 px on this frame.
  EXPECT_LT(error_px, 10.0);
}

}  // namespace
}  // namespace handpose
