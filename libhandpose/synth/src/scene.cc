#include "handpose/synth/scene.h"

#include <cmath>
#include <limits>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/core/parallel_for.h"

namespace handpose {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

double HitPlane(const Plane& plane, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  const double denominator = plane.normal.dot(direction);
  if (std::abs(denominator) < 1e-12) return kNone;
  const double t = (plane.offset - plane.normal.dot(origin)) / denominator;
  return t > 0 ? t : kNone;
}

// Whether a ray misses a sphere (squared radius): most rays miss most of the arm and the furniture,
// so a test against a sphere that holds the primitive spares them the exact one.
bool MissesBound(const Eigen::Vector3d& centre, double radius_squared, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& direction) {
  const Eigen::Vector3d oc = centre - origin;
  const double along = oc.dot(direction);
  return oc.squaredNorm() - along * along > radius_squared;
}

// A bounding radius with 1 mm of margin: the cull must never drop a ray the exact test would hit,
// rounding included.
double BoundRadiusSquared(double radius) { return (radius + 1.0) * (radius + 1.0); }

// A box with its inverse pose computed once, not once a ray, and its bounding sphere.
struct PreparedBox {
  Eigen::Isometry3d box_from_world;
  Eigen::Vector3d half_size;
  Eigen::Vector3d bound_centre;
  double bound_radius_squared = 0;
};

PreparedBox PrepareBox(const Box& box) {
  return {box.world_from_box.inverse(), box.half_size, box.world_from_box.translation(),
          BoundRadiusSquared(box.half_size.norm())};
}

double HitBox(const PreparedBox& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  if (MissesBound(box.bound_centre, box.bound_radius_squared, origin, direction)) return kNone;
  const Eigen::Vector3d o = box.box_from_world * origin;
  const Eigen::Vector3d d = box.box_from_world.linear() * direction;
  double near = -kNone, far = kNone;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (std::abs(o[i]) > box.half_size[i]) return kNone;
      continue;
    }
    double t0 = (-box.half_size[i] - o[i]) / d[i], t1 = (box.half_size[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    near = std::max(near, t0);
    far = std::min(far, t1);
  }
  if (near > far || far <= 0) return kNone;
  return near > 0 ? near : kNone;
}

double HitSphere(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d oc = origin - centre;
  const double b = oc.dot(direction), c = oc.squaredNorm() - radius * radius;
  const double discriminant = b * b - c;
  if (discriminant < 0) return kNone;
  const double t = -b - std::sqrt(discriminant);
  return t > 0 ? t : kNone;
}

// A capsule with its axis computed once, and its bounding sphere.
struct PreparedCapsule {
  Capsule capsule;
  Eigen::Vector3d axis_unit;  // from a to b; unused when length < 1e-9
  double length = 0;
  Eigen::Vector3d bound_centre;
  double bound_radius_squared = 0;
};

PreparedCapsule PrepareCapsule(const Capsule& capsule) {
  PreparedCapsule prepared;
  prepared.capsule = capsule;
  const Eigen::Vector3d axis = capsule.b - capsule.a;
  prepared.length = axis.norm();
  prepared.axis_unit = prepared.length < 1e-9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(axis / prepared.length);
  prepared.bound_centre = 0.5 * (capsule.a + capsule.b);
  prepared.bound_radius_squared = BoundRadiusSquared(0.5 * prepared.length + capsule.radius);
  return prepared;
}

// Ray (unit direction) against a capsule: the cylinder's side, then the two end spheres.
double HitCapsule(const PreparedCapsule& prepared, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  if (MissesBound(prepared.bound_centre, prepared.bound_radius_squared, origin, direction)) return kNone;
  const Capsule& capsule = prepared.capsule;
  const double length = prepared.length;
  double best = std::min(HitSphere(capsule.a, capsule.radius, origin, direction),
                         HitSphere(capsule.b, capsule.radius, origin, direction));
  if (length < 1e-9) return best;
  const Eigen::Vector3d& n = prepared.axis_unit;
  const Eigen::Vector3d oc = origin - capsule.a;
  const Eigen::Vector3d d_perp = direction - direction.dot(n) * n;
  const Eigen::Vector3d o_perp = oc - oc.dot(n) * n;
  const double a = d_perp.squaredNorm(), b = o_perp.dot(d_perp), c = o_perp.squaredNorm() - capsule.radius * capsule.radius;
  const double discriminant = b * b - a * c;
  if (a > 1e-12 && discriminant >= 0) {
    const double t = (-b - std::sqrt(discriminant)) / a;
    const double along = (oc + t * direction).dot(n);
    if (t > 0 && along >= 0 && along <= length) best = std::min(best, t);
  }
  return best;
}

}  // namespace

void SceneOptions::Check() const {
  CheckInput(wall_min_mm > 0 && wall_max_mm >= wall_min_mm, "SceneOptions", "wall distances must be positive and ordered");
  CheckInput(floor_min_mm > 0 && floor_max_mm >= floor_min_mm, "SceneOptions", "floor heights must be positive and ordered");
  CheckInput(max_boxes >= 0, "SceneOptions", "max_boxes must be >= 0");
}

Scene RandomRoom(const SceneOptions& options, double nearest_z, Rng& rng) {
  options.Check();
  Scene scene;
  const double wall = std::max(rng.Uniform(options.wall_min_mm, options.wall_max_mm), nearest_z + 400);
  const double floor = rng.Uniform(options.floor_min_mm, options.floor_max_mm);
  scene.planes.push_back({Eigen::Vector3d(0, 0, -1), -wall});          // wall at z = wall, facing the camera
  scene.planes.push_back({Eigen::Vector3d(0, -1, 0), -floor});         // floor at y = floor (y down)
  const int boxes = static_cast<int>(rng.UniformIndex(static_cast<std::uint64_t>(options.max_boxes) + 1));
  for (int i = 0; i < boxes; ++i) {
    Box box;
    // One draw a statement, last argument first: the order of a call's arguments is the compiler's,
    // and the scene must not depend on it.
    const double depth = rng.Uniform(150, 400);
    const double height = rng.Uniform(150, 400);
    const double width = rng.Uniform(150, 450);
    box.half_size = Eigen::Vector3d(width, height, depth);
    const double yaw = rng.Uniform(-0.8, 0.8);
    const double z = rng.Uniform(std::min(nearest_z, wall - box.half_size.z()), wall - box.half_size.z());
    const double x = rng.Uniform(-1500, 1500);
    box.world_from_box = Eigen::Translation3d(x, floor - box.half_size.y(), z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY());
    scene.boxes.push_back(box);
  }
  return scene;
}

void AddBody(Scene& scene, const Eigen::Vector3d& shoulder) {
  // The torso's centre line is 180 mm from the shoulder towards the body's midline (image centre);
  // the head sits above the neck. Sizes of an adult.
  const double side = shoulder.x() < 0 ? 1 : -1;
  const Eigen::Vector3d neck = shoulder + Eigen::Vector3d(side * 180, -40, 30);
  scene.capsules.push_back({neck + Eigen::Vector3d(0, 80, 40), neck + Eigen::Vector3d(0, 520, 60), 150});
  scene.capsules.push_back({neck + Eigen::Vector3d(0, -150, 20), neck + Eigen::Vector3d(0, -220, 20), 95});
}

void AddArm(Scene& scene, const Eigen::Vector3d& wrist, const Eigen::Vector3d& forearm_direction, const Eigen::Vector3d& shoulder,
            const ArmShape& arm) {
  const Eigen::Vector3d direction = forearm_direction.normalized();
  const Eigen::Vector3d elbow = wrist + arm.forearm_length_mm * direction;
  // The forearm starts where the model's forearm stub ends and reaches its full radius at 60 % of
  // its length; capsules of growing radius approximate the cone.
  constexpr double kStartMm = 25;
  constexpr int kSegments = 4;
  const double widening_end = 0.6 * arm.forearm_length_mm;
  for (int k = 0; k < kSegments; ++k) {
    const double from = kStartMm + (widening_end - kStartMm) * k / kSegments;
    const double to = k + 1 == kSegments ? arm.forearm_length_mm : kStartMm + (widening_end - kStartMm) * (k + 1) / kSegments;
    const double radius = arm.wrist_radius_mm + (arm.forearm_radius_mm - arm.wrist_radius_mm) * k / (kSegments - 1);
    scene.capsules.push_back({wrist + from * direction, wrist + to * direction, radius});
  }
  scene.capsules.push_back({elbow, shoulder, arm.forearm_radius_mm * 1.3});
  if (arm.sleeve_start_mm >= 0) {
    scene.capsules.push_back({wrist + std::max(kStartMm, arm.sleeve_start_mm) * direction, elbow, arm.sleeve_radius_mm});
    scene.capsules.push_back({elbow, shoulder, std::max(arm.sleeve_radius_mm, arm.forearm_radius_mm * 1.3) + 3});
  }
}

cv::Mat RaycastScene(const Scene& scene, const CameraIntrinsics& camera, const Eigen::Isometry3d& camera_from_world) {
  camera.Check();
  cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(0));
  const Eigen::Isometry3d world_from_camera = camera_from_world.inverse();
  const Eigen::Vector3d origin = world_from_camera.translation();
  std::vector<PreparedBox> boxes;
  for (const Box& box : scene.boxes) boxes.push_back(PrepareBox(box));
  std::vector<PreparedCapsule> capsules;
  for (const Capsule& capsule : scene.capsules) capsules.push_back(PrepareCapsule(capsule));
  ParallelFor(0, camera.height, [&](std::int64_t begin, std::int64_t end) {
    for (auto v = static_cast<int>(begin); v < end; ++v) {
      auto* row = depth.ptr<float>(v);
      for (int u = 0; u < camera.width; ++u) {
        const Eigen::Vector3d ray_camera((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
        const Eigen::Vector3d direction = (world_from_camera.linear() * ray_camera).normalized();
        double t = kNone;
        for (const Plane& plane : scene.planes) t = std::min(t, HitPlane(plane, origin, direction));
        for (const PreparedBox& box : boxes) t = std::min(t, HitBox(box, origin, direction));
        for (const PreparedCapsule& capsule : capsules) t = std::min(t, HitCapsule(capsule, origin, direction));
        if (t == kNone) continue;
        // z-depth in this camera: the ray's length times its z component in the camera frame.
        row[u] = static_cast<float>(t * ray_camera.z() / ray_camera.norm());
      }
    }
  });
  return depth;
}

}  // namespace handpose
