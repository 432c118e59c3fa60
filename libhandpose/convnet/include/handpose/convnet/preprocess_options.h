// How a depth frame becomes the network's input (paper section 5): a square crop around the hand,
// its side fixed in millimetres so the hand covers the same pixels at any distance, depth mapped to
// [0, 1] over a window around the hand (background and missing depth 1), local contrast normalised,
// and a pyramid of halvings. These settings are part of a trained model (its file stores them), since
// a network only works on inputs made the way its training inputs were.
#pragma once

#include <nlohmann/json.hpp>

namespace handpose {

struct PreprocessOptions {
  // Side of the square crop in millimetres at the hand's depth; in pixels it is
  // crop_side_mm * fx / depth, so it shrinks as the hand moves away.
  double crop_side_mm = 300;
  // Side of the finest pyramid level (the crop is resampled to it), pixels.
  int input_size = 96;
  // Pyramid levels, each half the side of the previous one (96, 48, 24).
  int levels = 3;
  // Depth window in millimetres centred on the hand's depth, mapped to [0, 1]; farther depth,
  // missing depth and pixels off the image read 1 (background), nearer depth 0.
  double depth_window_mm = 300;
  // Local contrast normalisation: side of the Gaussian kernel (odd) and its deviation in pixels (the
  // published code: 9 and 9/4), and the floor of the divisor (avoids blowing up flat regions).
  int lcn_kernel = 9;
  double lcn_sigma = 2.25;
  double lcn_epsilon = 1e-4;

  void Check() const;
  nlohmann::json ToJson() const;
  // Missing fields keep their defaults; wrong types or bad values are errors.
  static PreprocessOptions FromJson(const nlohmann::json& json);
};

}  // namespace handpose
