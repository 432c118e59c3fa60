// PNG reading and writing with libpng, for 8- and 16-bit images of 1, 3 or 4 channels. Unlike
// cv::imread, a damaged file is an error that says what is wrong (not a PNG, truncated, corrupt data)
// rather than an empty matrix. Channels are kept in the file's order (RGB, not OpenCV's BGR); writes
// are atomic.
#pragma once

#include <filesystem>

#include <opencv2/core/mat.hpp>

namespace handpose {

// Decodes a PNG file into CV_8UC{1,3,4} or CV_16UC{1,3,4}, channels in file order (grey, RGB, RGBA).
// Palette images are expanded to RGB, grey+alpha to RGBA. Throws Error naming the file on failure.
cv::Mat ReadPng(const std::filesystem::path& path);

// Encodes image (CV_8U or CV_16U with 1, 3 or 4 channels in RGB(A) order) as PNG, atomically.
void WritePng(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace handpose
