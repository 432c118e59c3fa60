#include "handpose/ik/initial_ik_pose.h"

#include <algorithm>

#include "handpose/core/error.h"
#include "handpose/model/fit_keypoints.h"

namespace handpose {

PoseCoefficients InitialIkPose(const IkObjective& objective, const std::vector<IkTarget>& targets, double scale,
                               double default_depth_mm) {
  CheckInput(targets.size() >= 3, "InitialIkPose", "needs at least three targets");
  std::vector<double> depths;
  for (const IkTarget& target : targets) {
    if (target.has_depth) depths.push_back(target.uvd.z());
  }
  double fill_depth = default_depth_mm;
  if (!depths.empty()) {
    std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
    fill_depth = depths[depths.size() / 2];
  }
  std::vector<KeypointTarget> points;
  points.reserve(targets.size());
  for (const IkTarget& target : targets) {
    const Eigen::Vector3d uvd(target.uvd.x(), target.uvd.y(), target.has_depth ? target.uvd.z() : fill_depth);
    points.push_back({target.keypoint, UvdToXyz(objective.camera(), uvd)});
  }
  return AlignRestPose(objective.model(), points, scale);
}

}  // namespace handpose
