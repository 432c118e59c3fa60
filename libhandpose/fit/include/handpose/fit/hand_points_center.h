// Where the hand's observed points are: the per-axis median of every camera's hand-mask readings,
// back-projected and moved into the reference camera's frame. Its shift from one frame to the next
// follows the hand's translation, which the fitting uses to move the previous frame's pose on before
// the swarm searches around it (fast motion otherwise leaves the swarm behind; docs/results.md,
// "Model fitting").
// The median keeps a few stray mask pixels from pulling it.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"

namespace handpose {

// depth[k]: CV_16UC1 mm of cameras[k]; masks[k]: CV_8UC1 of its size (non-zero = hand). Every
// `step`-th pixel in both directions is read. nullopt when fewer than min_points readings are hand.
std::optional<Eigen::Vector3d> HandPointsCenter(const std::vector<cv::Mat>& depth, const std::vector<cv::Mat>& masks,
                                                const std::vector<Camera>& cameras, int step = 2,
                                                int min_points = 50);

}  // namespace handpose
