// The hand's observed surface as a few points for DepthRefiner (ik/depth_refinement.h): the pixels of
// the cleaned forest mask that have depth, thinned to at most max_points on an even raster (every
// k-th such pixel in scan order, k the smallest that keeps the count within max_points), each
// back-projected through the camera to millimetres. Deterministic; points is reused (no allocation
// once it has grown to max_points).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"

namespace handpose {

// mask: CV_8UC1 (non-zero = hand); depth: CV_16UC1 in the camera's depth units, the mask's size.
// Throws Error on other types or sizes, or max_points < 1.
void SampleHandPoints(const cv::Mat& mask, const cv::Mat& depth, const CameraIntrinsics& camera, int max_points,
                      std::vector<Eigen::Vector3f>& points);

}  // namespace handpose
