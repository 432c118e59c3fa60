// Uses the installed library the way an outside program would.
#include <filesystem>
#include <iostream>

#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_image.h"
#include "handpose/core/depth_png.h"
#include "handpose/eval/joint_errors.h"

int main(int argc, char** argv) {
  const handpose::CameraIntrinsics camera = handpose::NyuCameraIntrinsics();
  const Eigen::Vector3d uvd(100.5, 200.25, 850);
  if ((handpose::XyzToUvd(camera, handpose::UvdToXyz(camera, uvd)) - uvd).norm() > 1e-9) return 1;
  std::cout << "uvd round trip ok" << std::endl;
  if (argc > 1 && std::filesystem::exists(argv[1])) {
    const cv::Mat depth = handpose::ReadDepthPng(argv[1], camera);
    std::cout << "valid depth pixels: " << handpose::CountValidDepth(depth) << std::endl;
  }
  return 0;
}
