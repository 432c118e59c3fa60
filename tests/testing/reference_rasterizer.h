// A CPU z-buffer rasteriser, the reference the GPU depth renderer is tested against. Same camera
// model (pixel centres at integers), perspective-correct depth (1/z interpolated), double precision,
// no culling. Slow and simple on purpose.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"

namespace handpose::testing {

// CV_32FC1 depth in mm of the triangles (camera frame), 0 where none.
cv::Mat RasterizeDepth(const Eigen::Matrix3Xf& vertices, const Eigen::Matrix3Xi& triangles, const CameraIntrinsics& camera);

}  // namespace handpose::testing
