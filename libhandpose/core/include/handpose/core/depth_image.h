// Depth images in handpose are cv::Mat of type CV_16UC1 holding millimetres, 0 meaning "no reading".
// Sensors with another unit (the RealSense SR305 counts 1/8 mm) are converted on reading through the
// camera's depth_unit_mm (camera.h), so everything downstream sees millimetres.
#pragma once

#include <string_view>

#include <opencv2/core/mat.hpp>

namespace handpose {

// Throws Error(context: ...) unless depth is a non-empty CV_16UC1 image.
void CheckDepthImage(const cv::Mat& depth, std::string_view context);

// Number of pixels with a reading (non-zero).
int CountValidDepth(const cv::Mat& depth);

// Converts raw sensor counts to millimetres: mm = round(raw * depth_unit_mm), saturated to 65535.
// Returns a copy of raw when depth_unit_mm is 1.
cv::Mat ConvertDepthUnitsToMillimetres(const cv::Mat& raw, double depth_unit_mm);

}  // namespace handpose
