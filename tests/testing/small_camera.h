// The NYU/PrimeSense camera at 1/divisor of its resolution (intrinsics scaled alike): small frames
// keep the rendering tests fast.
#pragma once

#include "handpose/core/camera_presets.h"

namespace handpose::testing {

inline CameraIntrinsics SmallNyuCamera(int divisor) {
  CameraIntrinsics camera = NyuCameraIntrinsics();
  camera.width /= divisor;
  camera.height /= divisor;
  camera.fx /= divisor;
  camera.fy /= divisor;
  camera.cx /= divisor;
  camera.cy /= divisor;
  return camera;
}

}  // namespace handpose::testing
