#include "handpose/track/sample_hand_points.h"

#include <cstdint>

#include "handpose/core/error.h"

namespace handpose {

void SampleHandPoints(const cv::Mat& mask, const cv::Mat& depth, const CameraIntrinsics& camera, int max_points,
                      std::vector<Eigen::Vector3f>& points) {
  CheckInput(mask.type() == CV_8UC1 && depth.type() == CV_16UC1, "SampleHandPoints",
             "needs an 8-bit mask and a 16-bit depth image");
  CheckInput(mask.size() == depth.size(), "SampleHandPoints", "mask and depth differ in size");
  CheckInput(max_points >= 1, "SampleHandPoints", "max_points must be >= 1");
  points.clear();
  std::int64_t candidates = 0;
  for (int v = 0; v < mask.rows; ++v) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    const std::uint16_t* d = depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < mask.cols; ++u) candidates += m[u] != 0 && d[u] != 0;
  }
  if (candidates == 0) return;
  const std::int64_t step = (candidates + max_points - 1) / max_points;
  std::int64_t index = 0;
  for (int v = 0; v < mask.rows; ++v) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    const std::uint16_t* d = depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (m[u] == 0 || d[u] == 0) continue;
      if (index++ % step != 0) continue;
      const double z = d[u] * camera.depth_unit_mm;
      points.emplace_back(static_cast<float>((u - camera.cx) * z / camera.fx),
                          static_cast<float>((v - camera.cy) * z / camera.fy), static_cast<float>(z));
    }
  }
}

}  // namespace handpose
