// A static synthetic scene seen by the three cameras of synth's rig (SynthCamera: cameras 2 and 3 at
// -45 and +45 degrees about the vertical axis through a point 700 mm in front of camera 1), at a
// reduced image size, with the structured-light sensor model: depth views with known extrinsics for
// the calibration tests.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"
#include "handpose/synth/scene.h"

namespace handpose::testing {

// NYU's intrinsics scaled to width x height (the same field of view).
CameraIntrinsics ScaledNyuIntrinsics(int width, int height);

// A RandomRoom (wall, floor, furniture) of seed with a few boxes and a body near the pivot, where
// the three cameras' views overlap.
Scene CalibrationScene(std::uint64_t seed);

// Camera k (1-3) of synth's rig with these intrinsics.
Camera RigCamera(const CameraIntrinsics& intrinsics, int k);

// Depth (CV_16UC1 mm) of the scene seen by camera, after the sensor model with the noise stream
// (seed, stream).
cv::Mat RenderSensorDepth(const Scene& scene, const Camera& camera, std::uint64_t seed, std::uint64_t stream);

// pose (camera_to_reference) turned by `degrees` about a random axis through the camera's centre and
// moved by `mm` in a random direction.
Eigen::Isometry3d PerturbPose(const Eigen::Isometry3d& pose, double degrees, double mm, std::uint64_t seed);

// Rotation angle between two poses (degrees) and distance between their translations (mm).
double RotationErrorDegrees(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double TranslationErrorMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace handpose::testing
