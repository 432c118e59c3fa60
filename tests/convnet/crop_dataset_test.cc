// LoadCropDataset on a small hand-made dataset in NYU's layout, and EvaluateHeatmaps through a
// network whose output is known (zero weights: the heat maps are its last biases).
#include <gtest/gtest.h>

#include <set>

#include <opencv2/imgproc.hpp>

#include "handpose/convnet/evaluate_heatmaps.h"
#include "handpose/convnet/load_crop_dataset.h"
#include "handpose/convnet/make_convnet_model.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/core/random.h"
#include "testing/small_camera.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

// Frames of a disc ("hand") at 550-650 mm with 36 keypoints scattered over it, one camera.
void WriteDiscDataset(const std::filesystem::path& dir, const CameraIntrinsics& camera, int frames, std::uint64_t seed) {
  Rng rng(seed);
  NyuJointData joints;
  joints.joint_names = NyuJointNames();
  joints.joint_uvd.resize(1);
  joints.joint_xyz.resize(1);
  for (int f = 1; f <= frames; ++f) {
    const double u = rng.Uniform(30, 50), v = rng.Uniform(22, 38), d = rng.Uniform(550, 650);
    cv::Mat depth(camera.height, camera.width, CV_16UC1, cv::Scalar(1500));
    cv::circle(depth, cv::Point(static_cast<int>(u), static_cast<int>(v)), 8, cv::Scalar(d), cv::FILLED);
    WriteDepthPng(dir / DatasetFrameFileName(FrameKind::kDepth, 1, f), depth, DepthPngEncoding::kNyuPacked);
    JointFrame uvd(kNyuJointCount, 3), xyz(kNyuJointCount, 3);
    for (int k = 0; k < kNyuJointCount; ++k) {
      uvd.row(k) << u + rng.Uniform(-7, 7), v + rng.Uniform(-7, 7), d + rng.Uniform(-20, 20);
      xyz.row(k) = UvdToXyz(camera, uvd.row(k).transpose()).transpose();
    }
    joints.joint_uvd[0].push_back(uvd);
    joints.joint_xyz[0].push_back(xyz);
  }
  WriteNyuJointData(dir / kJointDataFileName, joints);
}

class CropDatasetTest : public ::testing::Test {
 protected:
  CropDatasetTest() {
    options_.camera = testing::SmallNyuCamera(8);
    model_ = MakeUntrainedConvNetModel(SmallArchitecture(), kNyuEvaluationJointCount);
    WriteDiscDataset(dir_.path(), options_.camera, 6, 1);
  }
  testing::TempDir dir_;
  CropDatasetOptions options_;
  ConvNetModel model_;
};

TEST_F(CropDatasetTest, CropsAroundTheKeypointMeanWhateverTheThreadCount) {
  options_.parallel.num_threads = 1;
  const CropDataset serial = LoadCropDataset(dir_.path(), model_.preprocessing, options_);
  options_.parallel.num_threads = 3;
  const CropDataset parallel = LoadCropDataset(dir_.path(), model_.preprocessing, options_);
  ASSERT_EQ(serial.samples.size(), 6u);
  ASSERT_EQ(serial.keypoint_names.size(), 14u);
  EXPECT_EQ(serial.keypoint_names[13], "PALM_3");
  const NyuJointData joints = ReadNyuJointData(dir_ / kJointDataFileName);
  for (std::size_t i = 0; i < serial.samples.size(); ++i) {
    const CropSampleInfo& info = serial.info[i];
    EXPECT_EQ(info.frame, static_cast<int>(i) + 1);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k : NyuEvaluationJointIndices()) mean += joints.joint_uvd[0][i].row(k).transpose();
    mean /= 14;
    EXPECT_NEAR(info.crop.center_u, mean.x(), 1e-9);
    EXPECT_NEAR(info.crop.center_depth_mm, mean.z(), 1e-9);
    EXPECT_NEAR(info.crop.side_px, 300 * options_.camera.fx / mean.z(), 1e-9);
    const cv::Mat& crop = serial.samples[i].depth;
    ASSERT_EQ(crop.type(), CV_32FC1);
    ASSERT_EQ(crop.rows, 16);
    EXPECT_LT(crop.at<float>(8, 8), 0.7f) << "the disc is at the hand's depth";
    EXPECT_EQ(crop.at<float>(0, 0), 1.0f) << "the wall is background";
    for (std::size_t k = 0; k < 14; ++k) {
      const Eigen::Vector2d uv = joints.joint_uvd[0][i].row(NyuEvaluationJointIndices()[k]).head<2>().transpose();
      EXPECT_LT((serial.samples[i].keypoints[k] - info.crop.ImageToCrop(uv)).norm(), 1e-9);
    }
    EXPECT_EQ(cv::norm(crop, parallel.samples[i].depth, cv::NORM_INF), 0.0);
  }
}

TEST_F(CropDatasetTest, RefinerCropsAreCentredOnOneKeypointDrawnPerView) {
  options_.center = CropCenter::kOneKeypoint;
  options_.center_seed = 5;
  options_.parallel.num_threads = 1;
  const CropDataset serial = LoadCropDataset(dir_.path(), model_.preprocessing, options_);
  options_.parallel.num_threads = 3;
  const CropDataset parallel = LoadCropDataset(dir_.path(), model_.preprocessing, options_);
  ASSERT_EQ(serial.samples.size(), 6u);
  std::set<int> drawn;
  for (std::size_t i = 0; i < serial.samples.size(); ++i) {
    const CropSampleInfo& info = serial.info[i];
    ASSERT_GE(info.center_keypoint, 0);
    ASSERT_LT(info.center_keypoint, 14);
    EXPECT_EQ(parallel.info[i].center_keypoint, info.center_keypoint) << "the draw depends on the threads";
    drawn.insert(info.center_keypoint);
    const Eigen::Vector3d& centre = info.keypoints_uvd[static_cast<std::size_t>(info.center_keypoint)];
    EXPECT_NEAR(info.crop.center_u, centre.x(), 1e-9);
    EXPECT_NEAR(info.crop.center_v, centre.y(), 1e-9);
    EXPECT_NEAR(info.crop.center_depth_mm, centre.z(), 1e-9);
    // That keypoint lies at the crop's centre (pixel centres at integers: (size - 1) / 2).
    const Eigen::Vector2d at = serial.samples[i].keypoints[static_cast<std::size_t>(info.center_keypoint)];
    EXPECT_NEAR(at.x(), 7.5, 1e-9);
    EXPECT_NEAR(at.y(), 7.5, 1e-9);
  }
  EXPECT_GT(drawn.size(), 1u) << "every view centred on the same keypoint";
  for (std::size_t i = 0; i < serial.samples.size(); ++i) {
    EXPECT_EQ(serial.samples[i].only_heatmap, serial.info[i].center_keypoint) << "a sample trains its own map";
  }
  // Three crops a view, each on another keypoint, the view's crops one after another.
  options_.crops_per_view = 3;
  const CropDataset three = LoadCropDataset(dir_.path(), model_.preprocessing, options_);
  ASSERT_EQ(three.samples.size(), 18u);
  for (std::size_t view = 0; view < 6; ++view) {
    std::set<int> keypoints;
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_EQ(three.info[3 * view + j].frame, static_cast<int>(view) + 1);
      keypoints.insert(three.info[3 * view + j].center_keypoint);
    }
    EXPECT_EQ(keypoints.size(), 3u) << "view " << view;
  }
  options_.crops_per_view = 15;
  EXPECT_THROW(LoadCropDataset(dir_.path(), model_.preprocessing, options_), Error);
  options_.crops_per_view = 3;
  options_.center = CropCenter::kHand;
  const CropDataset hand = LoadCropDataset(dir_.path(), model_.preprocessing, options_);
  ASSERT_EQ(hand.samples.size(), 6u) << "one hand crop a view whatever crops_per_view says";
  for (const CropSampleInfo& info : hand.info) EXPECT_EQ(info.center_keypoint, -1);
}

TEST_F(CropDatasetTest, ErrorsNameTheFile) {
  const auto message = [&](const std::filesystem::path& dir, const CropDatasetOptions& options) {
    try {
      LoadCropDataset(dir, model_.preprocessing, options);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir_ / "nowhere", options_).find("no such dataset folder"), std::string::npos);
  CropDatasetOptions bad_index = options_;
  bad_index.keypoints.push_back(40);
  EXPECT_NE(message(dir_.path(), bad_index).find("joint_data.mat: camera 1 frame 1 has 36 keypoints"),
            std::string::npos);
  CropDatasetOptions bad_camera = options_;
  bad_camera.cameras = {2};
  EXPECT_NE(message(dir_.path(), bad_camera).find("has 1 camera(s)"), std::string::npos);
  WriteDepthPng(dir_ / "depth_1_0000003.png", cv::Mat(30, 40, CV_16UC1, cv::Scalar(700)));
  EXPECT_NE(message(dir_.path(), options_).find("depth_1_0000003.png: depth image is 40x30"), std::string::npos)
      << message(dir_.path(), options_);
  std::filesystem::remove(dir_ / "depth_1_0000003.png");
  EXPECT_NE(message(dir_.path(), options_).find("depth_1_0000003.png"), std::string::npos);
  std::filesystem::remove(dir_ / kJointDataFileName);
  EXPECT_NE(message(dir_.path(), options_).find("joint_data.mat: no such file"), std::string::npos);
}

TEST_F(CropDatasetTest, EvaluationOfANetworkWithKnownOutput) {
  const CropDataset dataset = LoadCropDataset(dir_.path(), model_.preprocessing, options_);
  // Zero weights: every heat map is its bias, here a Gaussian at a place of its own.
  ConvNetModel model = model_;
  model.parameters = ZeroParameters<float>(model.architecture);
  const int size = model.architecture.heatmap_size, plane = size * size;
  std::vector<float>& bias = model.parameters.tensors.back();
  for (int k = 0; k < 14; ++k) {
    const Eigen::Vector2d centre(0.8 + 0.1 * k, 2.2 - 0.07 * k);
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        bias[static_cast<std::size_t>(k * plane + y * size + x)] =
            static_cast<float>(std::exp(-(Eigen::Vector2d(x, y) - centre).squaredNorm() / 1.2));
      }
    }
  }
  HeatmapEvaluationOptions options;
  const std::vector<HeatmapPeak> peaks = FitHeatmapPeaks(bias, 14, size, options.peaks);
  double sum = 0, image_sum = 0, tips = 0;
  for (std::size_t i = 0; i < dataset.samples.size(); ++i) {
    for (std::size_t k = 0; k < 14; ++k) {
      const Eigen::Vector2d truth = dataset.info[i].crop.ImageToGrid(dataset.info[i].keypoints_uvd[k].head<2>(), size);
      const double error = (peaks[k].uv - truth).norm();
      sum += error;
      image_sum += error * dataset.info[i].crop.side_px / size;
      if (k == 0 || k == 2 || k == 4 || k == 6 || k == 8) tips += error;
    }
  }
  for (WeightPrecision precision : {WeightPrecision::kFloat32, WeightPrecision::kBfloat16}) {
    options.inference.fc_precision = precision;
    const HeatmapEvaluation evaluation = EvaluateHeatmaps(model, dataset, options);
    EXPECT_EQ(evaluation.views, 6);
    EXPECT_NEAR(evaluation.all.mean_uv_error_px, sum / 84, 1e-4);
    EXPECT_NEAR(evaluation.all.mean_image_error_px, image_sum / 84, 1e-3);
    ASSERT_EQ(evaluation.feature_types.size(), 4u);
    EXPECT_EQ(evaluation.feature_types[0].name, "palm");
    EXPECT_EQ(evaluation.feature_types[0].count, 18);
    EXPECT_EQ(evaluation.feature_types[1].name, "thumb");
    EXPECT_EQ(evaluation.feature_types[1].count, 12);
    EXPECT_EQ(evaluation.feature_types[3].name, "tips");
    EXPECT_NEAR(evaluation.feature_types[3].mean_uv_error_px, tips / 30, 1e-4);
    EXPECT_EQ(evaluation.ToJson().at("mean_uv_error_px").get<double>(), evaluation.all.mean_uv_error_px);
    EXPECT_EQ(evaluation.keypoints.size(), 14u);
  }
  // A network for other keypoints is refused.
  ConvNetModel three = MakeUntrainedConvNetModel(SmallArchitecture(), 3);
  three.parameters = ZeroParameters<float>(three.architecture);
  EXPECT_THROW(EvaluateHeatmaps(three, dataset), Error);
}

TEST(KeypointFeatureType, FollowsTheNyuNames) {
  EXPECT_EQ(KeypointFeatureType("F1_KNU3_A"), "tips");
  EXPECT_EQ(KeypointFeatureType("TH_KNU3_A"), "tips");
  EXPECT_EQ(KeypointFeatureType("TH_KNU2_B"), "thumb");
  EXPECT_EQ(KeypointFeatureType("F3_KNU2_B"), "knuckles");
  EXPECT_EQ(KeypointFeatureType("PALM_2"), "palm");
  EXPECT_EQ(KeypointFeatureType("wrist"), "other");
}

}  // namespace
}  // namespace handpose
