#include "handpose/core/depth_image.h"

#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "handpose/core/error.h"

namespace handpose {

void CheckDepthImage(const cv::Mat& depth, std::string_view context) {
  CheckInput(!depth.empty(), context, "depth image is empty");
  CheckInput(depth.type() == CV_16UC1, context,
             "depth image must be 16-bit single-channel millimetres (CV_16UC1), got type " +
                 std::to_string(depth.type()));
}

int CountValidDepth(const cv::Mat& depth) {
  CheckDepthImage(depth, "CountValidDepth");
  return cv::countNonZero(depth);
}

cv::Mat ConvertDepthUnitsToMillimetres(const cv::Mat& raw, double depth_unit_mm) {
  CheckDepthImage(raw, "ConvertDepthUnitsToMillimetres");
  CheckInput(std::isfinite(depth_unit_mm) && depth_unit_mm > 0, "ConvertDepthUnitsToMillimetres",
             "depth unit must be a positive number of millimetres");
  if (depth_unit_mm == 1.0) return raw.clone();
  cv::Mat millimetres;
  raw.convertTo(millimetres, CV_16U, depth_unit_mm);  // rounds and saturates
  return millimetres;
}

}  // namespace handpose
