#include "handpose/core/depth_png.h"

#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "handpose/core/camera.h"
#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"
#include "handpose/core/png_io.h"

namespace handpose {
namespace {

std::string Describe(const cv::Mat& image) {
  return std::to_string(image.depth() == CV_16U ? 16 : 8) + "-bit " + std::to_string(image.channels()) +
         "-channel";
}

// NYU's packing: depth = G << 8 | B, R always 0. A red channel that is not 0 is a colour image (NYU's
// rgb_*.png beside its depth_*.png), which would otherwise be read as depth.
cv::Mat UnpackNyu(const cv::Mat& rgb, const std::filesystem::path& path) {
  cv::Mat depth(rgb.size(), CV_16UC1);
  for (int y = 0; y < rgb.rows; ++y) {
    const cv::Vec3b* in = rgb.ptr<cv::Vec3b>(y);
    auto* out = depth.ptr<std::uint16_t>(y);
    for (int x = 0; x < rgb.cols; ++x) {
      if (in[x][0] != 0) {
        ThrowFileError(path, "not NYU's packed depth: its red channel is not 0 at pixel (" + std::to_string(x) + ", " +
                                 std::to_string(y) + "), a colour image?");
      }
      out[x] = static_cast<std::uint16_t>((in[x][1] << 8) | in[x][2]);
    }
  }
  return depth;
}

cv::Mat PackNyu(const cv::Mat& depth) {
  cv::Mat rgb(depth.size(), CV_8UC3);
  for (int y = 0; y < depth.rows; ++y) {
    const auto* in = depth.ptr<std::uint16_t>(y);
    cv::Vec3b* out = rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < depth.cols; ++x) {
      out[x] = cv::Vec3b(0, static_cast<std::uint8_t>(in[x] >> 8), static_cast<std::uint8_t>(in[x] & 0xff));
    }
  }
  return rgb;
}

}  // namespace

cv::Mat ReadDepthPng(const std::filesystem::path& path, DepthPngEncoding encoding) {
  const cv::Mat image = ReadPng(path);
  const bool grey16 = image.type() == CV_16UC1;
  const bool rgb8 = image.type() == CV_8UC3;
  if (encoding == DepthPngEncoding::kAuto) {
    if (!grey16 && !rgb8) {
      ThrowFileError(path, (image.depth() == CV_16U ? "a " : "an ") + Describe(image) +
                               " PNG is not a depth image (expected 16-bit grey or NYU's packed 8-bit RGB)");
    }
    encoding = grey16 ? DepthPngEncoding::kGrey16 : DepthPngEncoding::kNyuPacked;
  }
  if (encoding == DepthPngEncoding::kGrey16) {
    if (!grey16) ThrowFileError(path, "expected a 16-bit grey depth PNG, got a " + Describe(image) + " one");
    return image;
  }
  if (!rgb8) ThrowFileError(path, "expected NYU's packed 8-bit RGB depth PNG, got a " + Describe(image) + " one");
  return UnpackNyu(image, path);
}

cv::Mat ReadDepthPng(const std::filesystem::path& path, const CameraIntrinsics& camera, DepthPngEncoding encoding) {
  cv::Mat raw = ReadDepthPng(path, encoding);
  if (raw.cols != camera.width || raw.rows != camera.height) {
    ThrowFileError(path, "depth image is " + std::to_string(raw.cols) + "x" + std::to_string(raw.rows) +
                             ", the camera's is " + std::to_string(camera.width) + "x" +
                             std::to_string(camera.height));
  }
  return ConvertDepthUnitsToMillimetres(raw, camera.depth_unit_mm);
}

void WriteDepthPng(const std::filesystem::path& path, const cv::Mat& depth, DepthPngEncoding encoding) {
  CheckDepthImage(depth, path.string());
  WritePng(path, encoding == DepthPngEncoding::kNyuPacked ? PackNyu(depth) : depth);
}

cv::Mat ReadColorPng(const std::filesystem::path& path) {
  const cv::Mat image = ReadPng(path);
  if (image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 4)) {
    ThrowFileError(path, "expected an 8-bit RGB colour PNG, got a " + Describe(image) + " one");
  }
  cv::Mat bgr;
  cv::cvtColor(image, bgr, image.channels() == 3 ? cv::COLOR_RGB2BGR : cv::COLOR_RGBA2BGR);
  return bgr;
}

void WriteColorPng(const std::filesystem::path& path, const cv::Mat& bgr) {
  CheckInput(bgr.type() == CV_8UC3, "WriteColorPng", path.string() + ": expected an 8-bit BGR image");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  WritePng(path, rgb);
}

}  // namespace handpose
