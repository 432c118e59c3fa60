#include "handpose/model/skinned_mesh.h"

#include <gtest/gtest.h>

#include "handpose/core/error.h"
#include "handpose/model/influence_limit_error.h"
#include "handpose/model/linear_blend_skinning.h"
#include "testing/libhand_model.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

// A two-bone strip: vertices along x, weights blending from bone 0 to bone 1.
SkinnedMesh TwoBoneStrip() {
  SkinnedMesh mesh;
  Joint a{"a", -1, Eigen::Affine3d::Identity(), Eigen::Affine3d::Identity(), true};
  Joint b{"b", 0, Eigen::Affine3d(Eigen::Translation3d(10, 0, 0)), Eigen::Affine3d(Eigen::Translation3d(-10, 0, 0)), true};
  mesh.skeleton = Skeleton({a, b});
  for (int i = 0; i <= 4; ++i) {
    mesh.mesh.add_vertex(TriangleMesh::Point(5.0f * i, 0, 0));
    mesh.mesh.add_vertex(TriangleMesh::Point(5.0f * i, 1, 0));
    const float w = i / 4.0f;
    mesh.influences.push_back({{0, 1 - w}, {1, w}});
    mesh.influences.push_back({{0, 1 - w}, {1, w}});
  }
  for (int i = 0; i < 4; ++i) {
    using V = TriangleMesh::VertexHandle;
    mesh.mesh.add_face(V(2 * i), V(2 * i + 2), V(2 * i + 1));
    mesh.mesh.add_face(V(2 * i + 1), V(2 * i + 2), V(2 * i + 3));
  }
  for (auto& vertex : mesh.influences) {
    vertex.erase(std::remove_if(vertex.begin(), vertex.end(), [](const BoneInfluence& i) { return i.weight == 0; }), vertex.end());
  }
  return mesh;
}

TEST(LinearBlendSkinning, BlendsBoneTransformsByWeight) {
  const SkinnedMesh mesh = TwoBoneStrip();
  mesh.Check("strip");
  const LinearBlendSkinning skinning(mesh);
  // Bone b moves up by 8 mm: vertex i moves up by 8 * w_i.
  std::vector<Eigen::Affine3d> local = mesh.skeleton.RestLocalTransforms();
  local[1] = Eigen::Translation3d(0, 8, 0) * local[1];
  std::vector<Eigen::Affine3d> global;
  mesh.skeleton.ForwardKinematics(local, Eigen::Affine3d::Identity(), global);
  std::vector<SkinningMatrix> matrices;
  ComputeSkinningMatrices(mesh.skeleton, global, matrices);
  Eigen::Matrix3Xf posed;
  skinning.Skin(matrices, posed);
  for (int i = 0; i <= 4; ++i) {
    EXPECT_NEAR(posed(1, 2 * i), 8.0f * i / 4.0f, 1e-5f);
    EXPECT_NEAR(posed(0, 2 * i), 5.0f * i, 1e-5f);
  }
}

TEST(SkinnedMesh, ChecksWeightsBonesAndEmptiness) {
  SkinnedMesh mesh = TwoBoneStrip();
  mesh.influences[3][0].weight = 0.2f;
  try {
    mesh.Check("strip.dae");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("weights of vertex 3 sum to"), std::string::npos) << e.what();
  }
  mesh = TwoBoneStrip();
  mesh.influences[0][0].joint = 7;
  EXPECT_THROW(mesh.Check("strip"), Error);
  mesh = TwoBoneStrip();
  mesh.influences[1].clear();
  EXPECT_THROW(mesh.Check("strip"), Error);
  EXPECT_THROW(SkinnedMesh().Check("empty"), Error);
}

TEST(Skeleton, RejectsBadHierarchies) {
  Joint root{"root", -1, Eigen::Affine3d::Identity(), Eigen::Affine3d::Identity(), false};
  Joint child{"child", 0, Eigen::Affine3d::Identity(), Eigen::Affine3d::Identity(), false};
  EXPECT_NO_THROW(Skeleton({root, child}));
  EXPECT_THROW(Skeleton({child, root}), Error) << "parents must come first";
  EXPECT_THROW(Skeleton({root, root}), Error) << "names are unique";
  const Skeleton skeleton({root, child});
  EXPECT_EQ(skeleton.Find("child"), 1);
  EXPECT_TRUE(skeleton.IsInChain(0, 1));
  EXPECT_FALSE(skeleton.IsInChain(1, 0));
  EXPECT_THROW(skeleton.Require("thumb", "pose file fist.yml"), Error);
}

TEST(LimitInfluences, KeepsTheStrongestRenormalisedAndBoundsTheError) {
  const HandModel* model = testing::LibHandRightModel();
  if (!model) GTEST_SKIP() << testing::MissingSharedData(testing::kLibHandRightModel);
  const SkinnedMesh limited = LimitInfluences(model->mesh(), 4);
  EXPECT_EQ(limited.MaxInfluences(), 4);
  limited.Check("limited");
  const InfluenceLimitError error = MeasureInfluenceLimitError(*model, 4, 50);
  EXPECT_GT(error.vertices_changed, 0);
  EXPECT_GT(error.max_error_mm, 0.0);
  EXPECT_LT(error.mean_error_mm, 1.0) << "dropping the weakest influences moves vertices a little";
  EXPECT_EQ(MeasureInfluenceLimitError(*model, 9, 5).vertices_changed, 0);
}

}  // namespace
}  // namespace handpose
