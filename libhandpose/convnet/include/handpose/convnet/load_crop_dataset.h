// A labelled dataset folder (NYU layout, dataset_layout.h: depth_<camera>_<frame>.png and
// joint_data.mat; synth and fit-dataset write the same) turned into the ConvNet's training and test
// samples: for every camera view of every frame, the hand window around the labels' hand centre, the
// normalised depth crop (CropNormalizedDepth) and the chosen keypoints in crop pixels.
//
// The hand centre is the mean (u, v, d) of `center_keypoints`, by default the 14 evaluation keypoints.
// At run time the centre comes from the segmented hand pixels (their mean uvd), which the mean of
// keypoints spread over the palm and all five fingers approximates far better than a single palm
// point would; and a mean of 14 points is robust to any one of them. The crop's depth is that of
// the keypoints (joint centres, a few millimetres behind the surface), well inside the 300 mm window.
//
// For the keypoint refiner (keypoint_refiner.h) each view's crop is centred on one keypoint instead,
// drawn per view from a seed: at run time the refiner's crops are centred on the ConvNet's estimate of
// one keypoint, and training's random shifts (AugmentationOptions::max_shift_px) stand for that
// estimate's error.
//
// Frames are read in parallel, each into its own slot, so the result does not depend on the thread
// count. Errors name the file: a missing or unreadable depth PNG, a frame of the wrong size, a missing
// joint_data.mat, or keypoint indices that the file does not have.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "handpose/convnet/augment_crop.h"
#include "handpose/convnet/hand_crop.h"
#include "handpose/convnet/preprocess_options.h"
#include "handpose/core/camera.h"
#include "handpose/core/parallel_for.h"
#include "handpose/core/progress.h"

namespace handpose {

// What a view's crop is centred on.
enum class CropCenter {
  kHand,         // the mean of center_keypoints (the ConvNet's crops)
  kOneKeypoint,  // one of `keypoints`, drawn per view (the keypoint refiner's crops)
};

struct CropDatasetOptions {
  // Intrinsics of the dataset's cameras (the NYU preset by default; synth renders with it).
  CameraIntrinsics camera;
  // Indices into joint_data.mat's keypoints of the network's keypoints, in heat-map order
  // (default: NYU's 14 evaluation keypoints).
  std::vector<int> keypoints;
  // Indices whose mean uvd is the hand centre (default: the same 14).
  std::vector<int> center_keypoints;
  // The crops' centres, and the seed that draws each view's keypoint for kOneKeypoint (the draw of
  // view i is stream i of the seed, so it does not depend on the thread count).
  CropCenter center = CropCenter::kHand;
  std::uint64_t center_seed = 1;
  // kOneKeypoint: crops a view, each on another keypoint (a refiner's map k learns from the crops
  // centred on keypoint k alone, so one crop a view gives each map 1/14 of the views). The draw is
  // a shuffle of the keypoints from stream `view index` of center_seed. In [1, keypoints' count].
  int crops_per_view = 1;
  // Camera views to use, 1-based; empty for every camera of joint_data.mat.
  std::vector<int> cameras;
  // Threads reading frames.
  ParallelOptions parallel;

  CropDatasetOptions();
  void Check() const;
};

// One sample's provenance: where it came from, its window, and its keypoints in image coordinates.
struct CropSampleInfo {
  int camera = 1;  // 1-based, as in the file names
  int frame = 1;
  HandCrop crop;
  std::vector<Eigen::Vector3d> keypoints_uvd;  // the chosen keypoints, (u, v, d) in the image
  int center_keypoint = -1;                    // kOneKeypoint: the index (into them) the crop is centred on
};

struct CropDataset {
  std::filesystem::path directory;
  // The cameras' intrinsics (CropDatasetOptions::camera), to take keypoints back to 3D.
  CameraIntrinsics camera;
  // Names of the chosen keypoints (joint_data.mat's joint_names).
  std::vector<std::string> keypoint_names;
  // samples[i] and info[i] describe the same view, camera-major then frame order.
  std::vector<CropSample> samples;
  std::vector<CropSampleInfo> info;
};

// Reads every frame of joint_data.mat for the chosen cameras (for kOneKeypoint, crops_per_view samples a
// view, one after another). progress: (views read, views in all).
CropDataset LoadCropDataset(const std::filesystem::path& directory, const PreprocessOptions& preprocessing,
                            const CropDatasetOptions& options = {}, const ProgressCallback& progress = {});

}  // namespace handpose
