// The keypoint refiner, beyond the paper: a cascade after the ConvNet, as in Tompson, Goroshin, Jain,
// LeCun and Bregler, "Efficient Object Localization Using Convolutional Networks" (CVPR 2015). The
// paper's network sees the whole hand in a 300 mm crop and places each keypoint on an 18 x 18 grid,
// 16.7 mm a cell; its error on unseen views (about half a cell) is most of the tracker's. A second,
// smaller network (KeypointRefinerArchitecture, convnet/network_architecture.h) is trained on 96 mm
// crops each centred on one keypoint and shifted at random, as the first network's estimates are
// (`train-convnet --arch refiner --center keypoint --crop-side 96 --max-shift N`). At run time it sees
// a crop centred on each keypoint's estimate, and the peak of its heat map of that keypoint (8 mm a
// cell) replaces the estimate. The crop's depth is the depth looked up at the estimate (the hand's
// where there is none), as training's crops sit at their keypoint's depth.
//
// The refiner's model file is an ordinary ConvNet file whose preprocessing says how its crops are made.
#pragma once

#include <span>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/convnet/fit_heatmap_peak.h"
#include "handpose/convnet/inference_engine.h"
#include "handpose/core/camera.h"
#include "handpose/ik/make_ik_targets.h"

namespace handpose {

struct KeypointRefinerOptions {
  // The network's settings (weight precision, threads) and its heat maps' peak fits.
  InferenceOptions inference;
  HeatmapPeakOptions peaks;
  // A refined peak whose lobe holds less than this share of its map leaves the estimate; in [0, 1].
  double min_confidence = 0.3;
  // Nor does a peak further than this from the crop's centre, as a fraction of the crop's half side
  // (the crop was then too far off to show the keypoint's surroundings); in (0, 2].
  double max_move = 0.8;
  // The depth of each crop: looked up at the estimate as for the IK's targets.
  DepthLookupOptions depth_lookup;

  void Check() const;
};

class KeypointRefiner {
 public:
  // model is used by reference and must outlive the refiner. Throws Error when its banks do not match
  // its pyramid levels.
  KeypointRefiner(const ConvNetModel& model, const CameraIntrinsics& camera, const KeypointRefinerOptions& options = {});

  const ConvNetModel& model() const { return *model_; }

  // Moves observations[k] (the estimate of the refiner's heat map k; those with confidence 0 are left)
  // to the refiner's peak in a crop centred on it. depth: CV_16UC1 of the camera's size;
  // hand_depth_mm bounds the depth look-up; radii_mm, empty or one a keypoint, are the keypoints'
  // sphere radii at the hand's scale (depth_lookup.radius_offset_factor, as for the IK's targets).
  // Returns how many moved. Throws Error when the count of observations is not the network's count of
  // heat maps, or that of the radii not the observations'.
  int Refine(const cv::Mat& depth, double hand_depth_mm, std::vector<KeypointObservation>& observations,
             std::span<const double> radii_mm = {});

 private:
  const ConvNetModel* model_;
  CameraIntrinsics camera_;
  KeypointRefinerOptions options_;
  InferenceEngine engine_;
  std::vector<const float*> levels_;
};

}  // namespace handpose
