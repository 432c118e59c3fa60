// The world around a synthetic hand: a floor and a wall, furniture-like boxes, and the person the
// hand belongs to (torso, head, upper arm and forearm as capsules and an ellipsoid), as analytic
// primitives ray-cast on the CPU. Coordinates are the reference camera's frame (mm, y down).
#pragma once

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"
#include "handpose/core/random.h"
#include "handpose/synth/synth_user.h"

namespace handpose {

struct Plane {
  Eigen::Vector3d normal;  // unit, pointing into the free half-space
  double offset = 0;       // points x with normal . x = offset lie on it
};

struct Box {
  Eigen::Isometry3d world_from_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_size = Eigen::Vector3d::Ones();
};

struct Capsule {
  Eigen::Vector3d a, b;
  double radius = 1;
};

struct Scene {
  std::vector<Plane> planes;
  std::vector<Box> boxes;
  std::vector<Capsule> capsules;
};

struct SceneOptions {
  // Distance of the wall behind the person (mm) and height of the floor below the camera (mm).
  double wall_min_mm = 1800, wall_max_mm = 3500;
  double floor_min_mm = 700, floor_max_mm = 1300;
  // Furniture-like boxes standing on the floor.
  int max_boxes = 3;
  // Whether the person (torso and head, with the arm) is drawn behind the hand.
  bool body = true;

  void Check() const;
};

// A random room: wall, floor and boxes behind `nearest_z` (mm, the closest the room may come).
Scene RandomRoom(const SceneOptions& options, double nearest_z, Rng& rng);

// Adds the person whose right shoulder is at `shoulder`, facing the camera: torso and head.
void AddBody(Scene& scene, const Eigen::Vector3d& shoulder);

// Adds the arm of the hand: a forearm from the wrist back along the forearm direction, widening from
// the wrist (a chain of capsules), the upper arm from the elbow to the shoulder, and the sleeve if any.
void AddArm(Scene& scene, const Eigen::Vector3d& wrist, const Eigen::Vector3d& forearm_direction,
            const Eigen::Vector3d& shoulder, const ArmShape& arm);

// Depth (CV_32FC1, mm, 0 = nothing) of the scene seen by a camera; camera_from_world maps the
// reference frame into that camera's frame. All cores.
cv::Mat RaycastScene(const Scene& scene, const CameraIntrinsics& camera, const Eigen::Isometry3d& camera_from_world);

}  // namespace handpose
