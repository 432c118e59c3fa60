#include "handpose/forest/flood_fill_depth.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"

namespace handpose {

cv::Mat FloodFillDepth(const cv::Mat& seeds, const cv::Mat& depth, const cv::Mat& allowed, float depth_step_mm, int max_steps) {
  CheckDepthImage(depth, "FloodFillDepth");
  CheckInput(seeds.type() == CV_8UC1 && seeds.size() == depth.size(), "FloodFillDepth", "seeds must be CV_8UC1 of the depth's size");
  CheckInput(allowed.empty() || (allowed.type() == CV_8UC1 && allowed.size() == depth.size()), "FloodFillDepth",
             "allowed must be empty or CV_8UC1 of the depth's size");
  CheckInput(std::isfinite(depth_step_mm) && depth_step_mm >= 0, "FloodFillDepth", "the depth step must be finite and >= 0");
  CheckInput(max_steps >= -1, "FloodFillDepth", "max_steps must be >= 0, or -1 for no bound");
  cv::Mat filled(depth.size(), CV_8UC1, cv::Scalar(0));
  // Breadth first, so a pixel's step count (kept beside the queue) is its distance from the seeds.
  std::vector<cv::Point> queue;
  std::vector<int> steps;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      if (seeds.at<std::uint8_t>(v, u)) {
        filled.at<std::uint8_t>(v, u) = 255;
        queue.emplace_back(u, v);
        steps.push_back(0);
      }
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const cv::Point p = queue[head];
    const int next = steps[head] + 1;
    if (max_steps >= 0 && next > max_steps) continue;
    const float d = depth.at<std::uint16_t>(p);
    for (const cv::Point step : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
      const cv::Point q = p + step;
      if (q.x < 0 || q.y < 0 || q.x >= depth.cols || q.y >= depth.rows || filled.at<std::uint8_t>(q)) continue;
      if (!allowed.empty() && !allowed.at<std::uint8_t>(q)) continue;
      const float dq = depth.at<std::uint16_t>(q);
      if (dq == 0 || d == 0 || std::abs(dq - d) >= depth_step_mm) continue;
      filled.at<std::uint8_t>(q) = 255;
      queue.push_back(q);
      steps.push_back(next);
    }
  }
  return filled;
}

}  // namespace handpose
