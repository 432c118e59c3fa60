#include "handpose/model/decimate_skinned_mesh.h"

#include <gtest/gtest.h>

#include "handpose/core/binary_file.h"
#include "handpose/core/error.h"
#include "handpose/model/hand_model.h"
#include "handpose/model/hand_model_file.h"
#include "testing/libhand_model.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

const char* kHighResolution = "libhand/hand_palm_parent_short_wrist_right.dae";

TEST(DecimateSkinnedMesh, BringsLibHandsSourceToThePapersFaceCount) {
  const auto path = testing::SharedDataFile(kHighResolution);
  if (!path) GTEST_SKIP() << testing::MissingSharedData(kHighResolution);
  const HandModel source = LoadHandModel(*path);
  DecimationReport report;
  const SkinnedMesh decimated = DecimateSkinnedMesh(source.mesh(), {3381, 60}, &report);
  // Each edge collapse removes two triangles, so an odd target is met to within one.
  EXPECT_NEAR(decimated.triangle_count(), 3381, 1);
  EXPECT_EQ(report.triangles_before, 20149);
  EXPECT_EQ(report.triangles_after, decimated.triangle_count());
  EXPECT_LT(report.max_error_mm, 2.0);
  EXPECT_LT(report.mean_error_mm, 0.3);
  EXPECT_GT(report.mean_error_mm, 0.0);
  decimated.Check("decimated");
  // Surviving vertices keep their weights: posing the decimated mesh moves each vertex exactly like
  // the same vertex of the full mesh.
  const HandModel small(decimated, source.keypoints(), source.source());
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose[coeff::kPositionZ] = 500;
  pose[coeff::FingerKnuckleMid(1)] = -1.0;
  pose[coeff::kThumbK1Phi] = -0.5;
  Eigen::Matrix3Xf full_posed, small_posed;
  source.PoseMesh(pose, 1.0, full_posed);
  small.PoseMesh(pose, 1.0, small_posed);
  const Eigen::Matrix3Xf full_rest = RestPositions(source.mesh()), small_rest = RestPositions(decimated);
  for (int v = 0; v < decimated.vertex_count(); v += 97) {
    Eigen::Index match = 0;
    (full_rest.colwise() - small_rest.col(v)).colwise().squaredNorm().minCoeff(&match);
    EXPECT_LT((full_posed.col(match) - small_posed.col(v)).norm(), 1e-3f) << "vertex " << v;
  }
}

TEST(DecimateSkinnedMesh, RejectsTargetsItCannotMeet) {
  const HandModel* model = testing::LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  EXPECT_THROW(DecimateSkinnedMesh(model->mesh(), {10000, 60}), Error);
  EXPECT_THROW(DecimateSkinnedMesh(model->mesh(), {2, 60}), Error);
}

TEST(PointToMeshDistances, MeasuresDistanceToTheNearestTriangle) {
  Eigen::Matrix3Xf vertices(3, 3);
  vertices << 0, 10, 0, 0, 0, 10, 0, 0, 0;
  Eigen::Matrix3Xi triangles(3, 1);
  triangles << 0, 1, 2;
  Eigen::Matrix3Xf points(3, 3);
  points << 2, 20, -3, 2, 0, -4, 5, 0, 0;  // above the inside, beyond a corner, beyond another corner
  const std::vector<float> distances = PointToMeshDistances(points, vertices, triangles);
  EXPECT_NEAR(distances[0], 5, 1e-5);
  EXPECT_NEAR(distances[1], 10, 1e-5);
  EXPECT_NEAR(distances[2], 5, 1e-5);
}

TEST(HandModelFile, RoundTripKeepsMeshWeightsAndKeypoints) {
  const HandModel* model = testing::LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  testing::TempDir dir;
  WriteHandModelFile(dir / "hand.hand", *model);
  const HandModel read = LoadHandModel(dir / "hand.hand");
  EXPECT_EQ(read.mesh().vertex_count(), model->mesh().vertex_count());
  EXPECT_EQ(read.mesh().triangle_count(), model->mesh().triangle_count());
  EXPECT_EQ(read.mesh().source_face_count, 3381);
  EXPECT_EQ(read.keypoints().size(), 36u);
  EXPECT_EQ(read.source().source_vertex_count, 1722);
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose[coeff::kPositionZ] = 500;
  pose[coeff::FingerPhi(2)] = -0.7;
  Eigen::Matrix3Xf a, b;
  model->PoseMesh(pose, 1.0, a);
  read.PoseMesh(pose, 1.0, b);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0f);
  const auto ka = model->KeypointPositions(pose), kb = read.KeypointPositions(pose);
  for (std::size_t k = 0; k < ka.size(); ++k) EXPECT_EQ(ka[k], kb[k]);
}

TEST(HandModelFile, TruncatedAndForeignFilesAreErrors) {
  const HandModel* model = testing::LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  testing::TempDir dir;
  WriteHandModelFile(dir / "hand.hand", *model);
  const std::size_t size = std::filesystem::file_size(dir / "hand.hand");
  for (std::size_t cut : {std::size_t{10}, size / 3, size - 5}) {
    testing::WriteTruncatedCopy(dir / "hand.hand", dir / "cut.hand", cut);
    EXPECT_THROW(LoadHandModel(dir / "cut.hand"), Error) << cut;
  }
  WriteVersionedFile(dir / "forest.hand", {"forest", 1, {}, "x"});
  EXPECT_THROW(LoadHandModel(dir / "forest.hand"), Error);
  WriteVersionedFile(dir / "future.hand", {"hand-model", kHandModelFileVersion + 1, {}, "x"});
  EXPECT_THROW(LoadHandModel(dir / "future.hand"), Error);
}

}  // namespace
}  // namespace handpose
