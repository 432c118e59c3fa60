#include "handpose/model/load_skinned_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "handpose/core/error.h"
#include "testing/temp_dir.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::MissingSharedData;
using testing::SharedDataFile;

constexpr double kLibHandMillimetresPerUnit = 58;

TEST(LoadSkinnedMesh, LibHandColladaHasThePapersCounts) {
  const std::string name = "libhand/hand_palm_parent_medium_wrist_dec_0.05_right.dae";
  const auto path = SharedDataFile(name);
  if (!path) GTEST_SKIP() << MissingSharedData(name);
  const ImportedSkinnedMesh imported = LoadSkinnedMesh(*path, {kLibHandMillimetresPerUnit});
  const SkinnedMesh& mesh = imported.skinned;
  EXPECT_EQ(imported.source_vertex_count, 1722);
  EXPECT_LE(mesh.vertex_count() - 1722, 3 * 7) << "at most the 7 non-manifold triangles detached";
  EXPECT_EQ(imported.detached_triangles, 7);
  EXPECT_EQ(imported.degenerate_triangles, 0);
  EXPECT_EQ(mesh.source_face_count, 3381);
  EXPECT_EQ(mesh.triangle_count(), 3382) << "3,380 triangles and one quad split in two";
  EXPECT_EQ(mesh.skeleton.size(), 22);
  EXPECT_EQ(mesh.MaxInfluences(), 9);
  EXPECT_GE(mesh.skeleton.Find("root"), 0);
  EXPECT_EQ(mesh.skeleton.joint(0).name, "root");
  EXPECT_FALSE(mesh.skeleton.joint(mesh.skeleton.Find("root")).skinned);
  EXPECT_TRUE(mesh.skeleton.joint(mesh.skeleton.Find("finger4joint3")).skinned);
  EXPECT_LT(imported.source_to_model.linear().determinant(), 0) << "the right hand is a mirrored left";
  double influences = 0;
  for (const auto& vertex : mesh.influences) influences += static_cast<double>(vertex.size());
  EXPECT_NEAR(influences / mesh.vertex_count(), 2.9, 0.1);
}

TEST(LoadSkinnedMesh, LeftAndHighResolutionLibHandFiles) {
  const std::string left = "libhand/hand_palm_parent_medium_wrist_dec_0.05.dae";
  const std::string high = "libhand/hand_palm_parent_short_wrist_right.dae";
  if (!SharedDataFile(left) || !SharedDataFile(high)) GTEST_SKIP() << MissingSharedData(left);
  EXPECT_EQ(LoadSkinnedMesh(*SharedDataFile(left), {kLibHandMillimetresPerUnit}).source_vertex_count, 1721);
  const ImportedSkinnedMesh fine_import = LoadSkinnedMesh(*SharedDataFile(high), {kLibHandMillimetresPerUnit});
  const SkinnedMesh& fine = fine_import.skinned;
  EXPECT_EQ(fine_import.source_vertex_count, 10130);
  EXPECT_EQ(fine.triangle_count(), 20149);
}

TEST(LoadSkinnedMesh, WebXrGltfHand) {
  const std::string name = "webxr/generic-hand-right.glb";
  const auto path = SharedDataFile(name);
  if (!path) GTEST_SKIP() << MissingSharedData(name);
  const ImportedSkinnedMesh imported = LoadSkinnedMesh(*path);
  EXPECT_EQ(imported.skinned.vertex_count(), 1360);
  EXPECT_EQ(imported.skinned.triangle_count(), 2314);
  EXPECT_EQ(imported.skinned.skeleton.size(), 25);
  EXPECT_GE(imported.skinned.skeleton.Find("index-finger-tip"), 0);
  // Metres to millimetres: a hand is 150-250 mm long.
  const Eigen::Matrix3Xf points = RestPositions(imported.skinned);
  const float extent = (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).maxCoeff();
  EXPECT_GT(extent, 150);
  EXPECT_LT(extent, 250);
}

double SignedVolume(const SkinnedMesh& mesh) {
  const Eigen::Matrix3Xf p = RestPositions(mesh);
  const Eigen::Matrix3Xi t = Triangles(mesh);
  double volume = 0;
  for (Eigen::Index f = 0; f < t.cols(); ++f) {
    volume += p.col(t(0, f)).cast<double>().dot(p.col(t(1, f)).cast<double>().cross(p.col(t(2, f)).cast<double>())) / 6;
  }
  return volume;
}

TEST(LoadSkinnedMesh, TrianglesFaceOutwardsEvenForMirroredFiles) {
  for (const char* name : {"libhand/hand_palm_parent_medium_wrist_dec_0.05_right.dae",
                           "libhand/hand_palm_parent_medium_wrist_dec_0.05.dae", "webxr/generic-hand-right.glb"}) {
    const auto path = SharedDataFile(name);
    if (!path) GTEST_SKIP() << MissingSharedData(name);
    const double volume = SignedVolume(LoadSkinnedMesh(*path, {std::string(name).ends_with(".dae") ? kLibHandMillimetresPerUnit : 0}).skinned);
    EXPECT_GT(volume, 1e5) << name << ": a hand encloses a few hundred cm3";
  }
}

TEST(LoadSkinnedMesh, BadFilesAreErrorsNamingTheFile) {
  testing::TempDir dir;
  EXPECT_THROW(LoadSkinnedMesh(dir / "missing.dae"), Error);
  testing::WriteBytes(dir / "broken.dae", "<?xml version=\"1.0\"?><COLLADA><libr");
  EXPECT_THROW(LoadSkinnedMesh(dir / "broken.dae"), Error);
  // A mesh without bones.
  testing::WriteBytes(dir / "plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  try {
    LoadSkinnedMesh(dir / "plain.obj");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no skinned mesh"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("plain.obj"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadSkinnedMesh(dir / "plain.obj", {-1}), Error);
}

}  // namespace
}  // namespace handpose
