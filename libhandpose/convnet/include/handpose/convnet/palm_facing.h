// How squarely a hand's palm faces the camera, from three of NYU's keypoints: the two sides of the
// wrist (PALM_1, PALM_2) and PALM_3, on the palm towards the fingers; all three move with the
// metacarpals, so the plane through them turns with the palm and not with the fingers. The result is
// the cosine between the palm's normal and the direction from the palm to the camera: +1 the palm
// straight at the camera, -1 the back of the hand, 0 edge-on.
//
// Why it matters: a right hand seen from the back has the silhouette of a left hand seen from the
// front, and a network that has seen few backs returns their mirror image (docs/results.md, "ConvNet");
// the heat-map evaluation splits its errors by this figure.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace handpose {

// keypoints_xyz[i] is the keypoint named names[i], in the camera's frame (mm). Empty when PALM_1,
// PALM_2 or PALM_3 is not among the names or the three are collinear.
std::optional<double> PalmFacing(const std::vector<std::string>& names, const std::vector<Eigen::Vector3d>& keypoints_xyz);

}  // namespace handpose
