#include "handpose/render/depth_renderer.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/camera_presets.h"
#include "handpose/core/error.h"
#include "handpose/core/random.h"
#include "handpose/model/decimate_skinned_mesh.h"
#include "handpose/model/hand_shape.h"
#include "handpose/model/mirror_hand_model.h"
#include "handpose/model/mirror_pose_coefficients.h"
#include "testing/libhand_model.h"
#include "testing/reference_rasterizer.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

PoseCoefficients SomePose(double z, int variant) {
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose.segment<3>(coeff::kPositionX) << 15.0 * variant, -10, z;
  pose.segment<3>(coeff::kOrientationX) << 0.2 * variant, 0.3, -0.1;
  pose[coeff::FingerKnuckleMid(1)] = -0.3 * variant;
  pose[coeff::FingerPhi(3)] = -0.5;
  pose[coeff::kThumbK1Phi] = -0.3;
  return pose;
}

// Pixels whose 3x3 neighbourhood is hand in both images: away from silhouettes, where a half-pixel
// difference in coverage rules is not a depth error.
cv::Mat Interior(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat both = (a > 0) & (b > 0);
  cv::erode(both, both, cv::Mat::ones(3, 3, CV_8U));
  return both;
}

TEST(DepthRenderer, AgreesWithTheCpuReferenceWithinAMillimetre) {
  const EglContext context;
  const HandModel& model = testing::DefaultHandModel();
  DepthRenderer renderer(context, model);
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  // The GPU skins with 4 influences; the default hand has no more, so the reference uses the same mesh.
  for (int variant = 0; variant < 3; ++variant) {
    const PoseCoefficients pose = SomePose(400 + 300 * variant, variant);
    const cv::Mat gpu = renderer.Render(pose, 1.0, camera);
    Eigen::Matrix3Xf vertices;
    model.PoseMesh(pose, 1.0, vertices);
    const cv::Mat cpu = testing::RasterizeDepth(vertices, Triangles(model.mesh()), camera);
    const cv::Mat interior = Interior(gpu, cpu);
    ASSERT_GT(cv::countNonZero(interior), 2000) << "the hand must be in view";
    cv::Mat difference;
    cv::absdiff(gpu, cpu, difference);
    double worst = 0;
    cv::minMaxLoc(difference, nullptr, &worst, nullptr, nullptr, interior);
    EXPECT_LT(worst, 1.0) << "variant " << variant;
    // Silhouettes agree too, up to edge pixels.
    const int gpu_pixels = cv::countNonZero(gpu > 0), cpu_pixels = cv::countNonZero(cpu > 0);
    EXPECT_NEAR(gpu_pixels, cpu_pixels, 0.02 * cpu_pixels);
  }
}

TEST(DepthRenderer, RendersALeftHandAsTheRightOnesMirrorImage) {
  const EglContext context;
  const HandModel& right = testing::DefaultHandModel();
  const HandModel left = MirrorHandModel(right);
  // With the principal point mid-image, the mirror through x = 0 flips the image's columns.
  CameraIntrinsics camera = NyuCameraIntrinsics();
  camera.cx = (camera.width - 1) / 2.0;
  for (SkinningPath path : {SkinningPath::kCpu, SkinningPath::kGpu}) {
    DepthRendererOptions options;
    options.skinning = path;
    DepthRenderer renderer(context, right, options);
    const PoseCoefficients pose = SomePose(600, 1);
    cv::Mat mirrored;
    cv::flip(renderer.Render(pose, 1.0, camera), mirrored, 1);
    renderer.SetModel(left);
    const cv::Mat rendered = renderer.Render(MirrorPoseCoefficients(pose), 1.0, camera);
    const cv::Mat interior = Interior(rendered, mirrored);
    ASSERT_GT(cv::countNonZero(interior), 2000) << "the hand must be in view";
    cv::Mat difference;
    cv::absdiff(rendered, mirrored, difference);
    double worst = 0;
    cv::minMaxLoc(difference, nullptr, &worst, nullptr, nullptr, interior);
    // Culling the wrong faces would show the hand's far side, centimetres deeper.
    EXPECT_LT(worst, 1.0) << (path == SkinningPath::kCpu ? "CPU" : "GPU") << " skinning";
    EXPECT_NEAR(cv::countNonZero(rendered > 0), cv::countNonZero(mirrored > 0), 0.01 * cv::countNonZero(mirrored > 0));
  }
}

TEST(DepthRenderer, LibHandRendersLikeTheReferenceToo) {
  const HandModel* libhand = testing::LibHandRightModel();
  if (!libhand) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  const EglContext context;
  DepthRenderer renderer(context, *libhand);
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  const PoseCoefficients pose = SomePose(600, 1);
  const cv::Mat gpu = renderer.Render(pose, 1.0, camera);
  // The reference skins with the same 4 influences as the GPU.
  const HandModel limited(LimitInfluences(libhand->mesh(), 4), libhand->keypoints(), libhand->source());
  Eigen::Matrix3Xf vertices;
  limited.PoseMesh(pose, 1.0, vertices);
  const cv::Mat cpu = testing::RasterizeDepth(vertices, Triangles(limited.mesh()), camera);
  cv::Mat difference;
  cv::absdiff(gpu, cpu, difference);
  const cv::Mat interior = Interior(gpu, cpu);
  const int off = cv::countNonZero((difference > 1.0) & interior);
  std::printf("LibHand: %d of %d interior pixels differ by more than 1 mm\n", off, cv::countNonZero(interior));
  EXPECT_LT(off, cv::countNonZero(interior) / 500);
}

TEST(DepthRenderer, ATileHoldsTheSameDepthAsThePoseRenderedAlone) {
  const EglContext context;
  const HandModel& model = testing::DefaultHandModel();
  DepthRenderer renderer(context, model);
  TileLayout layout;
  layout.camera = NyuCameraIntrinsics();
  layout.region = cv::Rect(160, 80, 320, 320);
  layout.tile_width = 64;
  layout.tile_height = 64;
  layout.tiles_per_row = 4;
  std::vector<PoseCoefficients> poses;
  for (int k = 0; k < 7; ++k) poses.push_back(SomePose(500 + 40 * k, k % 3));
  renderer.RenderTiles(poses, 1.0, layout);
  const cv::Mat tiles = renderer.ReadTiles();
  ASSERT_EQ(tiles.cols, 4 * 64);
  ASSERT_EQ(tiles.rows, 2 * 64);
  std::vector<cv::Mat> tile_images;
  for (int k = 0; k < 7; ++k) tile_images.push_back(renderer.Tile(tiles, k).clone());
  for (int k = 0; k < 7; ++k) {
    renderer.RenderTiles(std::span<const PoseCoefficients>(&poses[static_cast<std::size_t>(k)], 1), 1.0, layout);
    const cv::Mat alone = renderer.ReadTiles();
    const cv::Mat& tile = tile_images[static_cast<std::size_t>(k)];
    // Same pixels; depth equal up to float rounding of the framebuffer-size terms (a micrometre).
    EXPECT_EQ(cv::countNonZero(alone > 0), cv::countNonZero(tile > 0)) << "tile " << k;
    EXPECT_LT(cv::norm(alone, tile, cv::NORM_INF), 1e-3) << "tile " << k;
    EXPECT_GT(cv::countNonZero(tile > 0), 100) << "tile " << k << " shows the hand";
  }
}

// The data term on the CPU from read-back tiles, with the same pixel correspondence as the GPU.
double CpuTileScore(const cv::Mat& tile, const cv::Mat& observed, const cv::Rect& region, float clamp_mm) {
  double sum = 0;
  const double sx = static_cast<double>(region.width) / tile.cols, sy = static_cast<double>(region.height) / tile.rows;
  for (int j = 0; j < tile.rows; ++j) {
    for (int i = 0; i < tile.cols; ++i) {
      const int u = static_cast<int>(std::floor(region.x + (i + 0.5) * sx));
      const int v = static_cast<int>(std::floor(region.y + (j + 0.5) * sy));
      const float o = (u >= 0 && v >= 0 && u < observed.cols && v < observed.rows) ? observed.at<float>(v, u) : 0.0f;
      const float r = tile.at<float>(j, i);
      sum += o < 0 ? ((r > 0 && r < -o) ? clamp_mm : 0.0f) : (o > 0 ? std::min(std::abs(o - r), clamp_mm) : 0.0f);
    }
  }
  return sum;
}

class DepthRendererScoring : public ::testing::TestWithParam<ScoringPath> {};

TEST_P(DepthRendererScoring, ScoresEqualTheReferenceDataTermAndPeakAtTheTruePose) {
  const EglContext context;
  DepthRendererOptions options;
  options.scoring = GetParam();
  DepthRenderer renderer(context, testing::DefaultHandModel(), options);
  ASSERT_EQ(renderer.scoring(), GetParam());
  const CameraIntrinsics camera = NyuCameraIntrinsics();
  const PoseCoefficients truth = SomePose(550, 1);
  cv::Mat observed = renderer.Render(truth, 1.0, camera);
  // Occluders (negative depth): in front of the hand at the left edge of the region (a hidden model
  // costs nothing there), behind it along the top (a model seen there costs clamp_mm).
  observed(cv::Rect(170, 90, 40, 300)).setTo(-400);
  observed(cv::Rect(210, 90, 260, 30)).setTo(-900);
  renderer.SetObservedDepth(observed);
  std::vector<PoseCoefficients> poses;
  for (int k = 0; k < 16; ++k) {
    PoseCoefficients pose = truth;
    pose[coeff::kPositionX] += 2.0 * k;         // drifts right
    pose[coeff::FingerPhi(2)] += 0.05 * k;      // and unbends a finger
    poses.push_back(pose);
  }
  TileLayout layout;
  layout.camera = camera;
  layout.region = cv::Rect(170, 90, 300, 300);
  layout.tile_width = 100;
  layout.tile_height = 100;
  layout.tiles_per_row = 8;
  constexpr float kClamp = 30;
  renderer.RenderTiles(poses, 1.0, layout);
  const std::vector<float> gpu = renderer.ScoreTiles(kClamp);
  const cv::Mat tiles = renderer.ReadTiles();
  ASSERT_EQ(gpu.size(), poses.size());
  for (int k = 0; k < 16; ++k) {
    const double cpu = CpuTileScore(renderer.Tile(tiles, k), observed, layout.region, kClamp);
    EXPECT_NEAR(gpu[static_cast<std::size_t>(k)], cpu, 1e-3 * cpu + 1e-3) << "tile " << k;
    if (k > 0) {
      EXPECT_GT(gpu[static_cast<std::size_t>(k)], gpu[static_cast<std::size_t>(k - 1)]) << "tile " << k;
    }
  }
  // The truth still pays for the hand pixels under the far occluder, a constant.
  EXPECT_LT(gpu[0], 0.6 * gpu[15]) << "the true pose scores best";
}

INSTANTIATE_TEST_SUITE_P(BothPaths, DepthRendererScoring, ::testing::Values(ScoringPath::kGpu, ScoringPath::kCpu),
                         [](const ::testing::TestParamInfo<ScoringPath>& info) {
                           return info.param == ScoringPath::kGpu ? std::string("Gpu") : std::string("Cpu");
                         });

// A batch split between render threads: each share drawn into its own tiles of the whole batch's
// grid gives the same depth and scores, to the bit, as the batch drawn in one call.
TEST(DepthRenderer, SharesOfABatchDrawnIntoTheirOwnTilesMatchTheWholeBatch) {
  const EglContext context;
  for (const ScoringPath path : {ScoringPath::kGpu, ScoringPath::kCpu}) {
    DepthRendererOptions options;
    options.scoring = path;
    options.triangles = 1000;
    DepthRenderer renderer(context, testing::DefaultHandModel(), options);
    const CameraIntrinsics camera = NyuCameraIntrinsics();
    renderer.SetObservedDepth(renderer.Render(SomePose(560, 2), 1.0, camera));
    std::vector<PoseCoefficients> poses;
    for (int k = 0; k < 21; ++k) poses.push_back(SomePose(520 + 5 * k, k % 3));
    TileLayout layout;
    layout.camera = camera;
    layout.region = cv::Rect(150, 70, 340, 340);
    layout.tile_width = layout.tile_height = 48;
    layout.tiles_per_row = 8;
    renderer.RenderTiles(poses, 1.0, layout);
    const std::vector<float> whole_scores = renderer.ScoreTiles(40);
    const cv::Mat whole = renderer.ReadTiles();
    std::vector<cv::Mat> whole_tiles;
    for (int k = 0; k < 21; ++k) whole_tiles.push_back(renderer.Tile(whole, k).clone());
    const int shares[][2] = {{0, 11}, {11, 10}, {5, 3}};
    for (const auto& share : shares) {
      TileLayout part = layout;
      part.first_tile = share[0];
      part.tile_count = 21;
      renderer.RenderTiles(std::span<const PoseCoefficients>(poses.data() + share[0], static_cast<std::size_t>(share[1])), 1.0, part);
      const std::vector<float> scores = renderer.ScoreTiles(40);
      const cv::Mat tiles = renderer.ReadTiles();
      ASSERT_EQ(tiles.size(), whole.size());
      ASSERT_EQ(scores.size(), static_cast<std::size_t>(share[1]));
      for (int i = 0; i < share[1]; ++i) {
        const int k = share[0] + i;
        EXPECT_EQ(scores[static_cast<std::size_t>(i)], whole_scores[static_cast<std::size_t>(k)]) << "pose " << k;
        EXPECT_EQ(cv::norm(renderer.Tile(tiles, i), whole_tiles[static_cast<std::size_t>(k)], cv::NORM_INF), 0.0) << "pose " << k;
      }
    }
    TileLayout overflowing = layout;
    overflowing.first_tile = 15;
    overflowing.tile_count = 21;
    EXPECT_THROW(renderer.RenderTiles(std::span<const PoseCoefficients>(poses.data(), 7), 1.0, overflowing), Error)
        << "tiles 15-21 do not fit a grid of 21";
    overflowing.tile_count = 65;
    overflowing.first_tile = 0;
    EXPECT_THROW(renderer.RenderTiles(std::span<const PoseCoefficients>(poses.data(), 7), 1.0, overflowing), Error)
        << "a grid larger than max_poses";
  }
}

TEST(DepthRenderer, ACoarserMeshForTilesRendersNearlyTheSameDepth) {
  const EglContext context;
  DepthRendererOptions coarse_options;
  coarse_options.triangles = 1000;
  DepthRenderer full(context, testing::DefaultHandModel()), coarse(context, testing::DefaultHandModel(), coarse_options);
  const PoseCoefficients pose = SomePose(600, 2);
  const cv::Mat a = full.Render(pose, 1.0, NyuCameraIntrinsics()), b = coarse.Render(pose, 1.0, NyuCameraIntrinsics());
  cv::Mat difference;
  cv::absdiff(a, b, difference);
  const cv::Mat interior = Interior(a, b);
  EXPECT_LT(cv::mean(difference, interior)[0], 1.0) << "mm";
  EXPECT_NEAR(cv::countNonZero(a > 0), cv::countNonZero(b > 0), 0.03 * cv::countNonZero(a > 0));
}

TEST(DepthRenderer, SetModelDrawsAsARendererMadeWithThatModel) {
  const EglContext context;
  const HandModel& model = testing::DefaultHandModel();
  HandShape shape;
  shape.finger_lengths.factor = {1.1, 0.9, 1.05, 0.95, 1.08};
  shape.thickness_offset_mm = 3;
  const HandModel shaped = ApplyHandShape(model, shape);
  for (const SkinningPath path : {SkinningPath::kCpu, SkinningPath::kGpu}) {
    DepthRendererOptions options;
    options.skinning = path;
    DepthRenderer made(context, shaped, options), reshaped(context, model, options);
    const PoseCoefficients pose = SomePose(550, 1);
    const cv::Mat before = reshaped.Render(pose, 0.9, NyuCameraIntrinsics());
    reshaped.SetModel(shaped);
    const cv::Mat expected = made.Render(pose, 0.9, NyuCameraIntrinsics());
    const cv::Mat after = reshaped.Render(pose, 0.9, NyuCameraIntrinsics());
    EXPECT_EQ(cv::norm(after, expected, cv::NORM_INF), 0) << "skinning path " << static_cast<int>(path);
    EXPECT_GT(cv::countNonZero(after != before), 500) << "the shape shows";
  }
  // Another mesh, or a renderer that draws a decimation of its model, cannot take a model.
  DepthRenderer renderer(context, model);
  const HandModel coarser(DecimateSkinnedMesh(model.mesh(), {1000, 60}), model.keypoints(), model.source());
  EXPECT_THROW(renderer.SetModel(coarser), Error);
  DepthRendererOptions coarse;
  coarse.triangles = 1000;
  DepthRenderer decimating(context, model, coarse);
  EXPECT_THROW(decimating.SetModel(shaped), Error);
}

TEST(DepthRenderer, RejectsBadRequests) {
  const EglContext context;
  DepthRendererOptions four;
  four.max_poses = 4;
  DepthRenderer renderer(context, testing::DefaultHandModel(), four);
  TileLayout layout;
  layout.camera = NyuCameraIntrinsics();
  std::vector<PoseCoefficients> too_many(5, SomePose(500, 0));
  EXPECT_THROW(renderer.RenderTiles(too_many, 1.0, layout), Error);
  PoseCoefficients nan_pose = SomePose(500, 0);
  nan_pose[coeff::kThumbPhi] = std::nan("");
  EXPECT_THROW(renderer.Render(nan_pose, 1.0, layout.camera), Error);
  EXPECT_THROW(renderer.ReadTiles(), Error) << "nothing rendered yet";
  EXPECT_THROW(renderer.ScoreTiles(30), Error) << "nothing rendered yet";
  EXPECT_THROW(renderer.SetObservedDepth(cv::Mat(4, 4, CV_8UC1)), Error);
  DepthRendererOptions no_poses;
  no_poses.max_poses = 0;
  EXPECT_THROW(DepthRenderer(context, testing::DefaultHandModel(), no_poses), Error);
}

}  // namespace
}  // namespace handpose
