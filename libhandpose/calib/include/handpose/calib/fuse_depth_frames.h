// Several depth frames of a static scene fused into one, for calibration.
//
// A static scene seen for several frames gives several noisy readings a pixel; their median is a
// steadier depth (the sensor's noise and quantisation flicker from frame to frame) and drops pixels
// that read in only a few frames (flickering edges). A pixel is kept where at least half of the frames
// (rounded up) have a reading, and gets the median of those readings (the lower middle of an even count).
#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>

namespace handpose {

// frames: one or more CV_16UC1 images of one size (0 = no reading). Throws Error otherwise, naming the
// frame (1-based) that differs.
cv::Mat FuseDepthFrames(const std::vector<cv::Mat>& frames);

}  // namespace handpose
