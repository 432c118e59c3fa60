// The median filter of a binary mask, computed as a count: a pixel is set when more than half of the
// size x size window around it is set. On a 0/255 mask that is exactly what cv::medianBlur gives
// (with its replicated border), from one box sum instead of a median per window, which makes it
// several times faster at 640x480 — the forest's mask clean-up and the colour labels use it.
#pragma once

#include <opencv2/core/mat.hpp>

namespace handpose {

// mask: CV_8UC1, non-zero = set; size odd, in [1, 255]. Returns CV_8UC1, 255 = set.
cv::Mat MedianFilterMask(const cv::Mat& mask, int size);

// The images the count is made in.
struct MedianFilterBuffers {
  cv::Mat ones;    // CV_8UC1, 1 = set
  cv::Mat counts;  // CV_16UC1, set pixels in the window
};

// The same into `filtered` (which must not be `mask`); `filtered` and the buffers are reused when they
// already have the right size and type, so a stream of frames allocates nothing.
void MedianFilterMask(const cv::Mat& mask, int size, cv::Mat& filtered, MedianFilterBuffers& buffers);

}  // namespace handpose
