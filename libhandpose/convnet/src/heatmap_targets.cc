#include "handpose/convnet/heatmap_targets.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

std::vector<float> MakeHeatmapTargets(const std::vector<Eigen::Vector2d>& keypoints_heatmap_uv, int heatmap_size,
                                      double sigma) {
  CheckInput(heatmap_size >= 1, "heat-map targets", "heatmap_size must be >= 1");
  CheckInput(std::isfinite(sigma) && sigma > 0, "heat-map targets", "sigma must be > 0");
  const std::size_t plane = static_cast<std::size_t>(heatmap_size) * heatmap_size;
  std::vector<float> maps(keypoints_heatmap_uv.size() * plane);
  const double inverse = 1.0 / (2 * sigma * sigma);
  for (std::size_t k = 0; k < keypoints_heatmap_uv.size(); ++k) {
    const Eigen::Vector2d& uv = keypoints_heatmap_uv[k];
    CheckInput(uv.allFinite(), "heat-map targets", "keypoint " + std::to_string(k) + " is not finite");
    for (int y = 0; y < heatmap_size; ++y) {
      for (int x = 0; x < heatmap_size; ++x) {
        const double du = x - uv.x(), dv = y - uv.y();
        maps[k * plane + static_cast<std::size_t>(y * heatmap_size + x)] =
            static_cast<float>(std::exp(-(du * du + dv * dv) * inverse));
      }
    }
  }
  return maps;
}

}  // namespace handpose
