#include "handpose/forest/median_filter_mask.h"

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {

cv::Mat MedianFilterMask(const cv::Mat& mask, int size) {
  cv::Mat filtered;
  MedianFilterBuffers buffers;
  MedianFilterMask(mask, size, filtered, buffers);
  return filtered;
}

void MedianFilterMask(const cv::Mat& mask, int size, cv::Mat& filtered, MedianFilterBuffers& buffers) {
  CheckInput(mask.type() == CV_8UC1, "MedianFilterMask", "the mask must be CV_8UC1");
  CheckInput(size >= 1 && size <= 255 && size % 2 == 1, "MedianFilterMask", "the window size must be odd and in [1, 255]");
  CheckInput(filtered.data == nullptr || filtered.data != mask.data, "MedianFilterMask", "the output must not be the input");
  cv::threshold(mask, buffers.ones, 0, 1, cv::THRESH_BINARY);
  // Unnormalised 16-bit sums: up to 255 x 255 set pixels a window.
  cv::boxFilter(buffers.ones, buffers.counts, CV_16U, cv::Size(size, size), cv::Point(-1, -1), false, cv::BORDER_REPLICATE);
  cv::compare(buffers.counts, (size * size) / 2, filtered, cv::CMP_GT);
}

}  // namespace handpose
