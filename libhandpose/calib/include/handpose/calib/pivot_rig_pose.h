// Coarse rig poses: a camera turned about a vertical axis in front of the reference camera.
//
// The NYU rig (and handpose's synthetic one, synth's SynthCamera) places cameras 2 and 3 beside camera
// 1, turned by -45 and +45 degrees about the vertical (y) axis through a point some distance in front
// of camera 1, all looking at that point. Such a pose is a good enough start for ICP when no measured
// rig is at hand, and a family of them (yaw in steps) is the coarse search of CalibrateCameras.
#pragma once

#include <Eigen/Geometry>

namespace handpose {

// camera_to_reference of a camera turned by yaw_degrees about the y axis through (0, 0,
// pivot_distance_mm) of the reference frame: Translation(pivot) * RotationY(yaw) * Translation(-pivot).
Eigen::Isometry3d PivotRigPose(double yaw_degrees, double pivot_distance_mm);

// The preset yaw of camera k of a NYU-like rig: 0 for camera 1, -45 for camera 2, +45 for camera 3
// (synth's SynthCamera); Error for other k.
double PresetRigYawDegrees(int camera);

}  // namespace handpose
