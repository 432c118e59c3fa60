// Turns one raw depth buffer of a live sensor (OpenNI2's VideoFrameRef, or any driver that hands out
// rows of 16-bit counts) into the tracker's frame: CV_16UC1 millimetres, 0 = no reading. The sensor's
// unit (1 mm or 100 um for OpenNI2's DEPTH_1_MM / DEPTH_100_UM), a row stride in bytes and optional
// mirroring (OpenNI2 devices mirror by default) are taken into account. Kept apart from the OpenNI2
// source so that it is built and tested without the SDK or a camera.
#pragma once

#include <cstddef>
#include <cstdint>

#include <opencv2/core/mat.hpp>

namespace handpose {

struct SensorDepthLayout {
  int width = 0;
  int height = 0;
  // Bytes from one row's start to the next's (>= 2 * width).
  std::size_t stride_bytes = 0;
  // Millimetres per count (1 for DEPTH_1_MM, 0.1 for DEPTH_100_UM).
  double unit_mm = 1.0;
  // Flip left-right (a mirrored stream back to the camera's true view).
  bool mirrored = false;

  void Check() const;
};

// Writes into `depth` (reallocated only when its size or type differ, so a live loop does not
// allocate): counts * unit_mm rounded to whole millimetres, saturated at 65535.
void ConvertSensorDepth(const std::uint16_t* pixels, const SensorDepthLayout& layout, cv::Mat& depth);

}  // namespace handpose
