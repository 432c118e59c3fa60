#include "handpose/model/thicken_hand_mesh.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "testing/libhand_model.h"

namespace handpose {
namespace {

TEST(ThickenHandMesh, MovesEveryVertexOutwardAlongItsNormalAndKeepsTheRig) {
  const HandModel& model = testing::DefaultHandModel();
  constexpr double kOffset = 3.0;
  const HandModel thicker = ThickenHandMesh(model, kOffset);
  const Eigen::Matrix3Xf before = RestPositions(model.mesh()), after = RestPositions(thicker.mesh());
  ASSERT_EQ(before.cols(), after.cols());
  TriangleMesh surface = model.mesh().mesh;
  surface.request_face_normals();
  surface.request_vertex_normals();
  surface.update_normals();
  for (Eigen::Index v = 0; v < before.cols(); ++v) {
    const auto& normal = surface.normal(TriangleMesh::VertexHandle(static_cast<int>(v)));
    const Eigen::Vector3f step = after.col(v) - before.col(v);
    EXPECT_NEAR(step.norm(), kOffset, 1e-4) << "vertex " << v;
    EXPECT_NEAR(step.dot(Eigen::Vector3f(normal[0], normal[1], normal[2])), kOffset, 1e-4) << "vertex " << v;
  }
  // Outward: the enclosed volume grows by about the surface's area times the offset.
  const Eigen::Matrix3Xi triangles = Triangles(model.mesh());
  double area = 0, volume_before = 0, volume_after = 0;
  for (Eigen::Index t = 0; t < triangles.cols(); ++t) {
    const auto corner = [&](const Eigen::Matrix3Xf& points, int k) { return points.col(triangles(k, t)).cast<double>().eval(); };
    area += 0.5 * (corner(before, 1) - corner(before, 0)).cross(corner(before, 2) - corner(before, 0)).norm();
    volume_before += corner(before, 0).dot(corner(before, 1).cross(corner(before, 2))) / 6;
    volume_after += corner(after, 0).dot(corner(after, 1).cross(corner(after, 2))) / 6;
  }
  EXPECT_NEAR((volume_after - volume_before) / (area * kOffset), 1.0, 0.25);
  // Bones, skin and keypoints are the model's own.
  PoseCoefficients pose = PoseCoefficients::Zero();
  pose[coeff::kPositionZ] = 500;
  EXPECT_EQ(thicker.KeypointPositions(pose), model.KeypointPositions(pose));
  EXPECT_EQ(thicker.mesh().skeleton.joints().size(), model.mesh().skeleton.joints().size());
  EXPECT_EQ(thicker.mesh().influences.size(), model.mesh().influences.size());
  EXPECT_EQ(RestPositions(ThickenHandMesh(model, 0).mesh()), before);
}

TEST(ThickenHandMesh, RejectsOffsetsThatFoldTheSurface) {
  EXPECT_THROW(ThickenHandMesh(testing::DefaultHandModel(), 12), Error);
  EXPECT_THROW(ThickenHandMesh(testing::DefaultHandModel(), std::nan("")), Error);
}

}  // namespace
}  // namespace handpose
