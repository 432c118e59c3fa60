// KeypointRefiner through a network whose output is known: zero weights, so every heat map is its
// last bias, here a Gaussian at a known place of the refiner's grid (and two equal lobes for map 0).
#include "handpose/track/keypoint_refiner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <span>

#include "handpose/convnet/hand_crop.h"
#include "handpose/convnet/make_convnet_model.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

class KeypointRefinerTest : public ::testing::Test {
 protected:
  KeypointRefinerTest() : depth_(camera_.height, camera_.width, CV_16UC1, cv::Scalar(600)) {
    model_ = MakeUntrainedConvNetModel(SmallArchitecture(), 14);
    model_.preprocessing.crop_side_mm = 96;
    model_.parameters = ZeroParameters<float>(model_.architecture);
    const int size = model_.architecture.heatmap_size, plane = size * size;
    std::vector<float>& bias = model_.parameters.tensors.back();
    for (int k = 0; k < 14; ++k) {
      for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
          const Eigen::Vector2d at(x, y);
          double value = std::exp(-(at - peak_).squaredNorm() / 0.8);
          if (k == 0) value = std::exp(-(at - Eigen::Vector2d(0, 0)).squaredNorm() / 0.3) +
                              std::exp(-(at - Eigen::Vector2d(3, 3)).squaredNorm() / 0.3);
          bias[static_cast<std::size_t>(k * plane + y * size + x)] = static_cast<float>(value);
        }
      }
    }
    for (int k = 0; k < 14; ++k) observations_.push_back({Eigen::Vector2d(300 + 3 * k, 200 - 2 * k), 0.9});
  }

  // Where keypoint k's estimate goes: its map's fitted peak in a crop centred on it at the plane's
  // depth plus the surface offset (plus any radius offset: extra_mm).
  Eigen::Vector2d Expected(int k, double extra_mm = 0) const {
    const int size = model_.architecture.heatmap_size, plane = size * size;
    const std::span<const float> map(model_.parameters.tensors.back().data() + k * plane, static_cast<std::size_t>(plane));
    const HeatmapPeak peak = FitHeatmapPeak(map, size);
    EXPECT_LT((peak.uv - peak_).norm(), 0.2) << "the map's peak is where it was put";
    const Eigen::Vector2d& uv = observations_[static_cast<std::size_t>(k)].uv;
    const HandCrop crop = MakeHandCrop(camera_, Eigen::Vector3d(uv.x(), uv.y(), 610 + extra_mm), model_.preprocessing);
    return crop.GridToImage(peak.uv, size);
  }

  CameraIntrinsics camera_ = NyuCameraIntrinsics();
  cv::Mat depth_;
  ConvNetModel model_;
  Eigen::Vector2d peak_{2.3, 1.2};
  std::vector<KeypointObservation> observations_;
};

TEST_F(KeypointRefinerTest, MovesEachKeypointToItsMapsPeakInACropAroundIt) {
  KeypointRefinerOptions options;
  options.max_move = 2;  // map 0's lobes lie in the crop's corners
  KeypointRefiner refiner(model_, camera_, options);
  std::vector<KeypointObservation> refined = observations_;
  refined[5].confidence = 0;  // no estimate: left alone
  EXPECT_EQ(refiner.Refine(depth_, 600, refined), 13);
  for (int k = 1; k < 14; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (k == 5) {
      EXPECT_EQ(refined[i].uv, observations_[i].uv);
      continue;
    }
    EXPECT_LT((refined[i].uv - Expected(k)).norm(), 0.05) << k;
    EXPECT_GT((refined[i].uv - observations_[i].uv).norm(), 3.0) << "the peak is off the crop's centre";
    EXPECT_EQ(refined[i].confidence, observations_[i].confidence) << "the ConvNet's confidence is kept";
  }
  // Map 0 has two equal lobes: each holds half its mass, over the default floor of 0.3.
  EXPECT_NE(refined[0].uv, observations_[0].uv);
}

// With radii and a radius factor, each crop sits that much deeper, as the IK's targets do.
TEST_F(KeypointRefinerTest, CropsSitTheKeypointsRadiusBehindTheSkinWhenAsked) {
  KeypointRefinerOptions options;
  options.max_move = 2;
  options.depth_lookup.radius_offset_factor = 2;
  std::vector<double> radii(14);
  for (std::size_t k = 0; k < radii.size(); ++k) radii[k] = 5.0 + static_cast<double>(k);
  std::vector<KeypointObservation> refined = observations_;
  KeypointRefiner refiner(model_, camera_, options);
  EXPECT_EQ(refiner.Refine(depth_, 600, refined, radii), 14);
  for (int k = 1; k < 14; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_LT((refined[i].uv - Expected(k, 2 * radii[i])).norm(), 0.05) << k;
    EXPECT_GT((refined[i].uv - Expected(k)).norm(), 0.1) << k << ": a deeper crop is a smaller one";
  }
  std::vector<double> three(3, 5.0);
  EXPECT_THROW(refiner.Refine(depth_, 600, refined, three), Error);
}

TEST_F(KeypointRefinerTest, WeakOrFarPeaksLeaveTheEstimate) {
  KeypointRefinerOptions options;
  options.min_confidence = 0.6;
  options.max_move = 2;
  std::vector<KeypointObservation> refined = observations_;
  EXPECT_EQ(KeypointRefiner(model_, camera_, options).Refine(depth_, 600, refined), 13);
  EXPECT_EQ(refined[0].uv, observations_[0].uv) << "a lobe of half the mass is under 0.6";
  options = {};
  options.max_move = 0.05;  // the peak lies 0.4 of the half side from the centre
  refined = observations_;
  EXPECT_EQ(KeypointRefiner(model_, camera_, options).Refine(depth_, 600, refined), 0);
  for (std::size_t k = 0; k < 14; ++k) EXPECT_EQ(refined[k].uv, observations_[k].uv);
}

TEST_F(KeypointRefinerTest, BadInputIsRefused) {
  KeypointRefiner refiner(model_, camera_);
  std::vector<KeypointObservation> three(3);
  EXPECT_THROW(refiner.Refine(depth_, 600, three), Error);
  KeypointRefinerOptions options;
  options.max_move = 0;
  EXPECT_THROW(KeypointRefiner(model_, camera_, options), Error);
  options = {};
  options.min_confidence = 1.5;
  EXPECT_THROW(KeypointRefiner(model_, camera_, options), Error);
  ConvNetModel mismatched = model_;
  mismatched.preprocessing.levels = 2;
  EXPECT_THROW(KeypointRefiner(mismatched, camera_), Error);
}

}  // namespace
}  // namespace handpose
