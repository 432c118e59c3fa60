// The picture of a depth agreement (depth_agreement.h), for judging a fit on a frame without ground
// truth: the observed depth in grey, and over it each mask pixel coloured by how the fitted model
// explains it (green within the tolerance, orange covered by the model but further off, red not
// covered), and each model pixel outside the mask in blue. A good fit on a good mask is all green; a
// red finger is one the fit missed, a blue rim a model larger than the hand or a mask that lost the
// hand's edge. For looking at, not for measuring.
#pragma once

#include <opencv2/core/mat.hpp>

#include "handpose/track/depth_agreement.h"

namespace handpose {

// depth: CV_16UC1 mm; mask: CV_8UC1 (non-zero = hand); rendered: CV_32FC1 mm (0 = no model), all of
// one size, as MeasureDepthAgreement takes them. Returns 8-bit BGR of the depth's size; throws Error
// on other types or sizes.
cv::Mat DrawDepthAgreement(const cv::Mat& depth, const cv::Mat& mask, const cv::Mat& rendered,
                           const DepthAgreementOptions& options = {});

}  // namespace handpose
