// Whole depth images back-projected through a camera: the point clouds that calibration and fitting
// compare, and per-pixel xyz maps.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"

namespace handpose {

// Points (x, y, z) in millimetres of every pixel with a reading (and, if mask is given, a non-zero
// CV_8UC1 mask value), in row-major pixel order.
std::vector<Eigen::Vector3f> DepthToPointCloud(const CameraIntrinsics& camera, const cv::Mat& depth,
                                               const cv::Mat& mask = cv::Mat());

// A CV_32FC3 image of (x, y, z) per pixel; (0, 0, 0) where there is no reading.
cv::Mat DepthToXyzImage(const CameraIntrinsics& camera, const cv::Mat& depth);

}  // namespace handpose
