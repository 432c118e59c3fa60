// A picture of a depth frame for looking at: depth as grey (near = bright, 0 = black), the hand mask's
// outline, and keypoints (u, v) as dots with the skeleton of the NYU evaluation joints.
#pragma once

#include <opencv2/core/mat.hpp>

#include "handpose/core/joint_frames.h"

namespace handpose {

// depth: CV_16UC1 mm. mask: CV_8UC1 or empty. keypoints: rows (u, v, d), any number (36 NYU joints
// draw the fingers' chains). Returns 8-bit BGR.
cv::Mat DrawDepthPreview(const cv::Mat& depth, const cv::Mat& mask, const JointFrame& keypoints);

}  // namespace handpose
