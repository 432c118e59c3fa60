// Uses the installed library the way an outside program would: the camera model, a depth frame and,
// where the shipped models are installed (HANDPOSE_MODEL_DIR names them), the tracker on that frame.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "handpose/core/camera_presets.h"
#include "handpose/core/depth_image.h"
#include "handpose/core/depth_png.h"
#include "handpose/eval/joint_errors.h"
#include "handpose/track/hand_tracker.h"
#include "handpose/track/tracker_models.h"

int main(int argc, char** argv) {
  const handpose::CameraIntrinsics camera = handpose::NyuCameraIntrinsics();
  const Eigen::Vector3d uvd(100.5, 200.25, 850);
  if ((handpose::XyzToUvd(camera, handpose::UvdToXyz(camera, uvd)) - uvd).norm() > 1e-9) return 1;
  std::cout << "uvd round trip ok" << std::endl;
  if (argc > 1 && std::filesystem::exists(argv[1])) {
    const cv::Mat depth = handpose::ReadDepthPng(argv[1], camera);
    std::cout << "valid depth pixels: " << handpose::CountValidDepth(depth) << std::endl;
    if (std::getenv("HANDPOSE_MODEL_DIR") != nullptr) {
      const handpose::TrackerModels models = handpose::LoadTrackerModels();
      handpose::HandTracker tracker(models.forest, models.convnet, models.hand, camera);
      const handpose::TrackedFrame& frame = tracker.Track(depth, 1);
      std::cout << "tracked with " << models.convnet_path.string() << ": "
                << (frame.hand_found ? "hand found" : "no hand: " + frame.note) << std::endl;
    }
  }
  return 0;
}
