#include "handpose/model/generate_default_hand.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"
#include "handpose/model/decimate_skinned_mesh.h"
#include "handpose/model/surface_nets.h"

namespace handpose {
namespace {

// LibHand's skeleton in its scene frame (right hand, mm), rounded: head position, bone direction
// (frame y) and flexion axis (frame x). Frames are mirrored like LibHand's right hand (z = -x × y).
struct JointLayout {
  const char* name;
  const char* parent;
  Eigen::Vector3d head;
  Eigen::Vector3d y;
  Eigen::Vector3d x;
};

const std::vector<JointLayout>& LibHandSkeletonLayout() {
  static const std::vector<JointLayout> layout = {
      {"root", "", {-32.2, 5.4, -6.1}, {0, 0, 1}, {1, 0, 0}},
      {"metacarpals", "root", {58.0, 0, 0}, {-0.996, 0.060, -0.067}, {-0.060, -0.998, 0.002}},
      {"carpals", "metacarpals", {58.0, 0, 0}, {0.999, -0.041, -0.008}, {0.041, 0.999, 0.014}},
      {"finger5joint1", "metacarpals", {27.2, 12.0, -26.0}, {-0.829, 0.536, -0.161}, {-0.540, -0.842, -0.023}},
      {"finger5joint2", "finger5joint1", {-23.5, 44.8, -35.9}, {-0.995, 0.096, -0.029}, {-0.025, 0.051, 0.998}},
      {"finger5joint3", "finger5joint2", {-63.2, 48.7, -37.1}, {-0.988, -0.098, -0.122}, {-0.123, 0.004, 0.992}},
      {"Bone", "metacarpals", {-32.2, 5.4, -6.1}, {-0.214, -0.962, -0.168}, {0.977, -0.214, -0.018}},
      {"finger1joint1", "Bone", {-42.5, -41.0, -14.2}, {-0.894, -0.146, -0.424}, {0.305, -0.890, -0.337}},
      {"finger1joint2", "finger1joint1", {-71.8, -45.8, -28.1}, {-0.738, -0.068, -0.671}, {0.273, -0.940, -0.204}},
      {"finger1joint3", "finger1joint2", {-90.2, -47.5, -44.8}, {-0.382, 0.009, -0.924}, {0.236, -0.966, -0.106}},
      {"Bone.001", "metacarpals", {-32.2, 5.4, -6.1}, {-0.542, -0.818, 0.193}, {0.837, -0.545, 0.042}},
      {"finger2joint1", "Bone.001", {-52.1, -24.7, 1.1}, {-0.810, -0.047, -0.584}, {0.205, -0.956, -0.208}},
      {"finger2joint2", "finger2joint1", {-92.8, -27.0, -28.3}, {-0.728, 0.062, -0.683}, {0.046, -0.989, -0.139}},
      {"finger2joint3", "finger2joint2", {-108.8, -25.6, -43.3}, {-0.556, 0.221, -0.801}, {0.023, -0.960, -0.280}},
      {"Bone.002", "metacarpals", {-32.2, 5.4, -6.1}, {-0.957, -0.185, 0.222}, {0.221, -0.964, 0.150}},
      {"finger3joint1", "Bone.002", {-55.6, 0.9, -0.6}, {-0.983, -0.042, -0.178}, {0.040, -0.999, 0.012}},
      {"finger3joint2", "finger3joint1", {-105.6, -1.2, -9.7}, {-0.620, 0.111, -0.777}, {-0.109, -0.993, -0.055}},
      {"finger3joint3", "finger3joint2", {-128.9, 2.9, -38.8}, {-0.308, 0.190, -0.932}, {-0.007, -0.980, -0.198}},
      {"Bone.003", "metacarpals", {-32.2, 5.4, -6.1}, {-0.495, 0.731, 0.469}, {-0.244, -0.635, 0.733}},
      {"finger4joint1", "Bone.003", {-44.5, 23.6, 5.6}, {-0.993, 0.066, -0.102}, {-0.066, -0.998, -0.003}},
      {"finger4joint2", "finger4joint1", {-101.7, 27.4, -0.3}, {-0.870, 0.072, -0.487}, {-0.090, -0.996, 0.014}},
      {"finger4joint3", "finger4joint2", {-122.7, 29.1, -12.0}, {-0.704, -0.022, -0.710}, {-0.011, -0.999, 0.041}},
  };
  return layout;
}

// LibHand's right hand maps its raw mesh space to the scene by a mirror in y; keypoint offsets are
// given in raw space.
Eigen::Affine3d SourceToModel() {
  Eigen::Affine3d mirror = Eigen::Affine3d::Identity();
  mirror.linear() = Eigen::Vector3d(1, -1, 1).asDiagonal();
  return mirror;
}

Eigen::Affine3d Frame(const JointLayout& joint) {
  const Eigen::Vector3d y = joint.y.normalized();
  const Eigen::Vector3d x = (joint.x - joint.x.dot(y) * y).normalized();
  Eigen::Affine3d frame = Eigen::Affine3d::Identity();
  frame.linear().col(0) = x;
  frame.linear().col(1) = y;
  frame.linear().col(2) = -x.cross(y);
  frame.translation() = joint.head;
  return frame;
}

Skeleton BuildSkeleton() {
  std::vector<Joint> joints;
  std::vector<Eigen::Affine3d> global;
  for (const JointLayout& layout : LibHandSkeletonLayout()) {
    Joint joint;
    joint.name = layout.name;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (joints[j].name == layout.parent) joint.parent = static_cast<int>(j);
    }
    const Eigen::Affine3d frame = Frame(layout);
    joint.rest_local = joint.parent < 0 ? frame : global[static_cast<std::size_t>(joint.parent)].inverse() * frame;
    joint.inverse_bind = frame.inverse();
    joint.skinned = joint.name != "root";
    global.push_back(frame);
    joints.push_back(joint);
  }
  return Skeleton(std::move(joints));
}

// A segment of the hand's shape: a capsule tapering from radius ra at a to rb at b, squashed along
// `flatten` (a unit vector; 1 = round) and weighted to `joint`.
struct Segment {
  Eigen::Vector3f a, b;
  float ra, rb;
  int joint;
  Eigen::Vector3f flatten_axis = Eigen::Vector3f::UnitZ();
  float flatten = 1.0f;
};

// Distance to a round cone (Quilez), approximate but continuous, after squashing.
float RoundConeDistance(const Segment& s, const Eigen::Vector3f& point) {
  Eigen::Vector3f p = point;
  if (s.flatten != 1.0f) {
    const Eigen::Vector3f centre = 0.5f * (s.a + s.b);
    const float along = (p - centre).dot(s.flatten_axis);
    p -= along * (1.0f - 1.0f / s.flatten) * s.flatten_axis;
  }
  const Eigen::Vector3f ab = s.b - s.a;
  const float length_squared = ab.squaredNorm();
  const float t = length_squared > 1e-9f ? std::clamp((p - s.a).dot(ab) / length_squared, 0.0f, 1.0f) : 0.0f;
  const float radius = s.ra + t * (s.rb - s.ra);
  return (p - (s.a + t * ab)).norm() - radius;
}

// Polynomial smooth minimum (blend width k mm).
float SmoothMin(float a, float b, float k) {
  const float h = std::clamp(0.5f + 0.5f * (b - a) / k, 0.0f, 1.0f);
  return b + (a - b) * h - k * h * (1.0f - h);
}

float DistanceToSegmentAxis(const Segment& s, const Eigen::Vector3f& p) {
  const Eigen::Vector3f ab = s.b - s.a;
  const float length_squared = ab.squaredNorm();
  const float t = length_squared > 1e-9f ? std::clamp((p - s.a).dot(ab) / length_squared, 0.0f, 1.0f) : 0.0f;
  return (p - (s.a + t * ab)).norm();
}

std::vector<Segment> HandShape(const Skeleton& skeleton, const std::vector<Keypoint>& keypoints) {
  std::vector<Eigen::Affine3d> rest;
  skeleton.ForwardKinematics(skeleton.RestLocalTransforms(), Eigen::Affine3d::Identity(), rest);
  // Explicit return types: an Eigen expression returned by `auto` would dangle.
  const auto head = [&](const std::string& name) -> Eigen::Vector3f {
    return rest[static_cast<std::size_t>(skeleton.Require(name, "default hand"))].translation().cast<float>();
  };
  const auto keypoint = [&](const std::string& name) -> const Keypoint& {
    for (const Keypoint& k : keypoints) {
      if (k.name == name) return k;
    }
    throw Error("default hand: no keypoint " + name);
  };
  const auto keypoint_position = [&](const std::string& name) -> Eigen::Vector3f {
    const Keypoint& k = keypoint(name);
    return (rest[static_cast<std::size_t>(k.joint)] * k.local).cast<float>();
  };
  const auto radius = [&](const std::string& name, float factor) {
    return static_cast<float>(keypoint(name).radius_mm) * factor;
  };
  std::vector<Segment> shape;
  const int palm = skeleton.Require("metacarpals", "default hand");
  // Fingers F1 (little) .. F4 (index): three segments each, radii from the NYU spheres, ending in
  // the fingertip sphere's centre plus its radius.
  for (int f = 1; f <= 4; ++f) {
    const std::string finger = "finger" + std::to_string(f);
    const std::string label = "F" + std::to_string(f);
    const Eigen::Vector3f j1 = head(finger + "joint1"), j2 = head(finger + "joint2"), j3 = head(finger + "joint3");
    const Eigen::Vector3f tip = keypoint_position(label + "_KNU3_A");
    const Eigen::Vector3f direction = (tip - j3).normalized();
    shape.push_back({j1, j2, radius(label + "_KNU2_B", 1.05f), radius(label + "_KNU2_B", 0.92f),
                     skeleton.Require(finger + "joint1", "default hand")});
    shape.push_back({j2, j3, radius(label + "_KNU2_B", 0.9f), radius(label + "_KNU3_B", 0.85f),
                     skeleton.Require(finger + "joint2", "default hand")});
    shape.push_back({j3, tip + 0.25f * radius(label + "_KNU3_A", 1.0f) * direction, radius(label + "_KNU3_B", 0.75f),
                     radius(label + "_KNU3_A", 0.95f), skeleton.Require(finger + "joint3", "default hand")});
    // The metacarpal inside the palm, from near the wrist to the knuckle: flattened into the palm.
    const std::string root = f == 1 ? "Bone" : "Bone.00" + std::to_string(f - 1);
    const Eigen::Vector3f wrist_side = head("metacarpals") + 0.35f * (j1 - head("metacarpals"));
    shape.push_back({wrist_side, j1, 15.0f, radius(label + "_KNU2_B", 1.15f), skeleton.Require(root, "default hand"),
                     Eigen::Vector3f::UnitZ(), 0.8f});
  }
  // Palm core between wrist and knuckles, flattened (palm thickness about 25 mm).
  shape.push_back({head("metacarpals") + Eigen::Vector3f(-8, 0, 5), keypoint_position("PALM_3") + Eigen::Vector3f(4, -6, 3),
                   22.0f, 24.0f, palm, Eigen::Vector3f::UnitZ(), 0.75f});
  // Thumb: its base on the palm (thenar), then two segments to the tip.
  const Eigen::Vector3f t2 = head("finger5joint2"), t3 = head("finger5joint3");
  const Eigen::Vector3f thumb_tip = keypoint_position("TH_KNU3_A");
  shape.push_back({head("metacarpals") + Eigen::Vector3f(-10, 8, -8), t2, 15.0f, radius("TH_KNU2_B", 0.78f),
                   skeleton.Require("finger5joint1", "default hand")});
  shape.push_back({t2, t3, radius("TH_KNU2_B", 0.72f), radius("TH_KNU3_B", 0.68f), skeleton.Require("finger5joint2", "default hand")});
  shape.push_back({t3, thumb_tip + 0.25f * radius("TH_KNU3_A", 1.0f) * (thumb_tip - t3).normalized(), radius("TH_KNU3_B", 0.62f),
                   radius("TH_KNU3_A", 0.95f), skeleton.Require("finger5joint3", "default hand")});
  // Forearm stub along the carpals bone, oval in section.
  const Eigen::Vector3f wrist = head("carpals");
  const Eigen::Vector3f forearm_direction =
      (rest[static_cast<std::size_t>(skeleton.Require("carpals", "default hand"))].linear().col(1)).cast<float>();
  const Eigen::Vector3f dorsal(0, 0, 6);
  shape.push_back({wrist + dorsal, wrist + dorsal + 16.0f * forearm_direction, 25.0f, 27.0f, skeleton.Require("carpals", "default hand"),
                   Eigen::Vector3f::UnitZ(), 0.75f});
  return shape;
}

}  // namespace

void DefaultHandOptions::Check() const {
  CheckInput(voxel_mm >= 0.3 && voxel_mm <= 5, "DefaultHandOptions", "voxel_mm must lie in [0.3, 5]");
  CheckInput(target_triangles >= 500, "DefaultHandOptions", "target_triangles must be at least 500");
  CheckInput(weight_falloff_mm > 0, "DefaultHandOptions", "weight_falloff_mm must be positive");
  CheckInput(max_influences >= 1 && max_influences <= 8, "DefaultHandOptions", "max_influences must lie in [1, 8]");
}

HandModel GenerateDefaultHand(const DefaultHandOptions& options) {
  options.Check();
  SkinnedMesh mesh;
  mesh.skeleton = BuildSkeleton();
  ImportedSkinnedMesh placement;
  placement.skinned.skeleton = mesh.skeleton;
  placement.source_to_model = SourceToModel();
  placement.millimetres_per_unit = kLibHandMillimetresPerUnit;
  const std::vector<Keypoint> keypoints = PlaceKeypoints(placement, NyuKeypointDefinitions());
  const std::vector<Segment> shape = HandShape(mesh.skeleton, keypoints);

  // 1-2. The distance field and its surface.
  constexpr float kBlend = 6.0f;  // smooth-min width (mm): fills the webbing and the palm's edges
  const auto distance = [&](const Eigen::Vector3f& p) {
    float d = RoundConeDistance(shape[0], p);
    for (std::size_t s = 1; s < shape.size(); ++s) {
      // Fingers blend with the palm but stay apart from each other: a smaller blend between fingers.
      d = SmoothMin(d, RoundConeDistance(shape[s], p), kBlend);
    }
    return d;
  };
  Eigen::Vector3f low = Eigen::Vector3f::Constant(1e9f), high = Eigen::Vector3f::Constant(-1e9f);
  for (const Segment& s : shape) {
    const float r = std::max(s.ra, s.rb) + 2 * kBlend;
    low = low.cwiseMin(s.a.cwiseMin(s.b) - Eigen::Vector3f::Constant(r));
    high = high.cwiseMax(s.a.cwiseMax(s.b) + Eigen::Vector3f::Constant(r));
  }
  const auto step = static_cast<float>(options.voxel_mm);
  const Eigen::Vector3i size = ((high - low) / step).array().ceil().cast<int>() + 1;
  const SurfaceNetsMesh surface = ExtractSurfaceNets(distance, low, step, size);

  // 3. Skin weights from distances to the bone segments.
  for (const Eigen::Vector3f& p : surface.vertices) {
    mesh.mesh.add_vertex(TriangleMesh::Point(p.x(), p.y(), p.z()));
    std::vector<std::pair<float, int>> near;
    float nearest = 1e9f;
    std::vector<float> distances(shape.size());
    for (std::size_t s = 0; s < shape.size(); ++s) {
      distances[s] = std::max(0.5f, DistanceToSegmentAxis(shape[s], p) - std::min(shape[s].ra, shape[s].rb));
      nearest = std::min(nearest, distances[s]);
    }
    std::vector<float> joint_weight(static_cast<std::size_t>(mesh.skeleton.size()), 0.0f);
    for (std::size_t s = 0; s < shape.size(); ++s) {
      if (distances[s] > nearest + static_cast<float>(options.weight_falloff_mm)) continue;
      joint_weight[static_cast<std::size_t>(shape[s].joint)] += std::pow(1.0f / distances[s], 4.0f);
    }
    std::vector<BoneInfluence> influences;
    for (int j = 0; j < mesh.skeleton.size(); ++j) {
      if (joint_weight[static_cast<std::size_t>(j)] > 0) influences.push_back({j, joint_weight[static_cast<std::size_t>(j)]});
    }
    std::sort(influences.begin(), influences.end(), [](const BoneInfluence& a, const BoneInfluence& b) { return a.weight > b.weight; });
    if (influences.size() > static_cast<std::size_t>(options.max_influences)) influences.resize(static_cast<std::size_t>(options.max_influences));
    float total = 0;
    for (const BoneInfluence& influence : influences) total += influence.weight;
    for (BoneInfluence& influence : influences) influence.weight /= total;
    mesh.influences.push_back(influences);
  }
  mesh.mesh.request_vertex_normals();
  mesh.mesh.request_face_normals();
  AddTrianglesDetachingNonManifold(mesh, surface.triangles);
  mesh.mesh.update_normals();
  mesh.source_face_count = mesh.triangle_count();

  // 4. Down to the paper's face count.
  SkinnedMesh decimated = DecimateSkinnedMesh(mesh, {options.target_triangles, 60});
  HandModelSource source;
  source.source_vertex_count = decimated.vertex_count();
  source.millimetres_per_unit = kLibHandMillimetresPerUnit;
  source.source_to_model = SourceToModel();
  return HandModel(std::move(decimated), keypoints, source);
}

}  // namespace handpose
