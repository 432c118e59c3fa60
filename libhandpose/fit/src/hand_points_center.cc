#include "handpose/fit/hand_points_center.h"

#include <algorithm>

#include "handpose/core/error.h"

namespace handpose {
namespace {

double Median(std::vector<double>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

std::optional<Eigen::Vector3d> HandPointsCenter(const std::vector<cv::Mat>& depth, const std::vector<cv::Mat>& masks,
                                                const std::vector<Camera>& cameras, int step, int min_points) {
  CheckInput(depth.size() == cameras.size() && masks.size() == cameras.size(), "HandPointsCenter",
             "needs one depth image and one mask a camera");
  CheckInput(step >= 1 && min_points >= 1, "HandPointsCenter", "step and min_points must be >= 1");
  std::vector<double> x, y, z;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    CheckInput(depth[k].type() == CV_16UC1 && masks[k].type() == CV_8UC1 && depth[k].size() == masks[k].size(),
               "HandPointsCenter", "camera " + std::to_string(k + 1) + " needs 16-bit depth and an 8-bit mask of its size");
    for (int v = 0; v < depth[k].rows; v += step) {
      const auto* d = depth[k].ptr<std::uint16_t>(v);
      const auto* m = masks[k].ptr<std::uint8_t>(v);
      for (int u = 0; u < depth[k].cols; u += step) {
        if (m[u] == 0 || d[u] == 0) continue;
        const Eigen::Vector3d p = cameras[k].camera_to_reference * UvdToXyz(cameras[k].intrinsics, Eigen::Vector3d(u, v, d[u]));
        x.push_back(p.x());
        y.push_back(p.y());
        z.push_back(p.z());
      }
    }
  }
  if (static_cast<int>(x.size()) < min_points) return std::nullopt;
  return Eigen::Vector3d(Median(x), Median(y), Median(z));
}

}  // namespace handpose
