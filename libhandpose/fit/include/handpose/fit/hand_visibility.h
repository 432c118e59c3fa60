// How much of a posed hand a camera saw. Where something that is not the hand (the forearm, the
// other hand, an object) lies in front of the model, the fitting objective charges nothing for the
// model's pixels there, so the depth cannot tell where the hidden fingers are: any placement behind
// the occluder scores the same, and a search that moves fingers widely (the finger restarts) finds
// lower F by tucking a finger that mismatched somewhere visible in behind it. The share of the
// model hidden this way tells the fitting when to trust such moves.
//
// A model pixel (rendered depth > 0) over an observed reading is hidden when the reading lies more
// than occlusion_mm in front of the model and outside the hand mask; pixels with no reading are not
// counted (the camera says nothing there).
#pragma once

#include <opencv2/core/mat.hpp>

namespace handpose {

struct HandVisibility {
  int model_pixels = 0;   // model pixels over an observed reading
  int hidden_pixels = 0;  // of those, behind something that is not the hand
  // hidden_pixels / model_pixels; 0 when the model covers no reading.
  double HiddenFraction() const;
  HandVisibility& operator+=(const HandVisibility& other);
};

// observed_depth and rendered_depth: CV_16UC1 mm (0: none), hand_mask: CV_8UC1 (non-zero: hand), all
// of one size.
HandVisibility MeasureHandVisibility(const cv::Mat& observed_depth, const cv::Mat& hand_mask,
                                     const cv::Mat& rendered_depth, double occlusion_mm = 20);

}  // namespace handpose
