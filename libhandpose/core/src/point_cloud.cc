#include "handpose/core/point_cloud.h"

#include <opencv2/core.hpp>

#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

void CheckSize(const CameraIntrinsics& camera, const cv::Mat& depth, const char* context) {
  CheckDepthImage(depth, context);
  CheckInput(depth.cols == camera.width && depth.rows == camera.height, context,
             "depth image size " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                 " differs from the camera's " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
}

}  // namespace

std::vector<Eigen::Vector3f> DepthToPointCloud(const CameraIntrinsics& camera, const cv::Mat& depth,
                                               const cv::Mat& mask) {
  CheckSize(camera, depth, "DepthToPointCloud");
  CheckInput(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == depth.size()), "DepthToPointCloud",
             "mask must be CV_8UC1 of the depth image's size");
  const float inv_fx = static_cast<float>(1.0 / camera.fx);
  const float inv_fy = static_cast<float>(1.0 / camera.fy);
  const auto cx = static_cast<float>(camera.cx);
  const auto cy = static_cast<float>(camera.cy);
  std::vector<Eigen::Vector3f> points;
  points.reserve(static_cast<std::size_t>(cv::countNonZero(depth)));
  for (int v = 0; v < depth.rows; ++v) {
    const auto* row = depth.ptr<std::uint16_t>(v);
    const std::uint8_t* mask_row = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (row[u] == 0 || (mask_row && mask_row[u] == 0)) continue;
      const float z = row[u];
      points.emplace_back((static_cast<float>(u) - cx) * z * inv_fx, (static_cast<float>(v) - cy) * z * inv_fy, z);
    }
  }
  return points;
}

cv::Mat DepthToXyzImage(const CameraIntrinsics& camera, const cv::Mat& depth) {
  CheckSize(camera, depth, "DepthToXyzImage");
  cv::Mat xyz(depth.size(), CV_32FC3, cv::Scalar::all(0));
  const float inv_fx = static_cast<float>(1.0 / camera.fx);
  const float inv_fy = static_cast<float>(1.0 / camera.fy);
  const auto cx = static_cast<float>(camera.cx);
  const auto cy = static_cast<float>(camera.cy);
  for (int v = 0; v < depth.rows; ++v) {
    const auto* row = depth.ptr<std::uint16_t>(v);
    auto* out = xyz.ptr<cv::Vec3f>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (row[u] == 0) continue;
      const float z = row[u];
      out[u] = cv::Vec3f((static_cast<float>(u) - cx) * z * inv_fx, (static_cast<float>(v) - cy) * z * inv_fy, z);
    }
  }
  return xyz;
}

}  // namespace handpose
