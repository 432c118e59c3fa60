// Depth frames as PNG files: 16-bit grey (the common format, handpose's own) and the packed RGB of the
// NYU Hand Pose Dataset, which stores depth in millimetres as (G << 8) | B in an 8-bit RGB image.
#pragma once

#include <filesystem>

#include <opencv2/core/mat.hpp>

namespace handpose {

struct CameraIntrinsics;

enum class DepthPngEncoding {
  kAuto,       // reading only: 16-bit grey -> kGrey16, 8-bit RGB -> kNyuPacked
  kGrey16,     // 16-bit single-channel PNG
  kNyuPacked,  // 8-bit RGB, depth = (G << 8) | B, R unused (0 when written)
};

// Reads a depth PNG into CV_16UC1 raw sensor counts (millimetres for NYU and handpose files). Throws
// Error naming the file when it is not a PNG, is damaged, or its format is not the requested encoding.
cv::Mat ReadDepthPng(const std::filesystem::path& path, DepthPngEncoding encoding = DepthPngEncoding::kAuto);

// Reads a depth PNG taken by camera: checks that its size is the camera's and converts its units to
// millimetres with camera.depth_unit_mm.
cv::Mat ReadDepthPng(const std::filesystem::path& path, const CameraIntrinsics& camera,
                     DepthPngEncoding encoding = DepthPngEncoding::kAuto);

// Writes a CV_16UC1 depth image as PNG in the given encoding (kAuto means kGrey16), atomically.
void WriteDepthPng(const std::filesystem::path& path, const cv::Mat& depth,
                   DepthPngEncoding encoding = DepthPngEncoding::kGrey16);

// Reads an 8-bit colour PNG (RGB or RGBA) into CV_8UC3 in OpenCV's BGR order.
cv::Mat ReadColorPng(const std::filesystem::path& path);

// Writes an 8-bit BGR image (OpenCV's order, what the Draw* functions return) as an RGB PNG, atomically.
void WriteColorPng(const std::filesystem::path& path, const cv::Mat& bgr);

}  // namespace handpose
