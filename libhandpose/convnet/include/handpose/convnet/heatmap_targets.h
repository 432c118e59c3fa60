// Training targets: one heat map per keypoint, a 2D Gaussian of peak 1 centred on the keypoint's
// position in heat-map pixels (HandCrop::ImageToGrid with the heat-map size), as the paper's
// networks learn to output (section 5.1). A keypoint outside the map gives a map that is its
// Gaussian's tail, or zero far away.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace handpose {

// heatmap_size^2 values a keypoint, keypoint after keypoint, row-major:
//   exp(-((x - u)^2 + (y - v)^2) / (2 sigma^2)).
std::vector<float> MakeHeatmapTargets(const std::vector<Eigen::Vector2d>& keypoints_heatmap_uv, int heatmap_size,
                                      double sigma);

}  // namespace handpose
