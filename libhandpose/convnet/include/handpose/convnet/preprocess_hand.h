// The paper's preprocessing (section 5): from a depth frame and the hand's centre, the input pyramid
// of the network. Steps: crop the HandCrop window (bilinear resampling to input_size^2 of the depth
// already mapped to [0, 1] over the window around the hand's depth, so background and holes, at 1,
// blend smoothly at the silhouette); then level 0 is that crop, each next level the previous one
// halved by 2 x 2 averaging; each level is local-contrast normalised on its own:
//   v = x - G * x,   y = v / max(sqrt(G * v^2), mean over the level of sqrt(G * v^2), epsilon),
// G the normalised Gaussian (lcn_kernel, lcn_sigma), borders replicated (Torch's
// SpatialContrastiveNormalization, used by the published code, computes the same).
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "handpose/convnet/hand_crop.h"
#include "handpose/convnet/preprocess_options.h"
#include "handpose/core/camera.h"

namespace handpose {

struct HandInput {
  HandCrop crop;
  // levels CV_32FC1 images, finest first (96, 48, 24 by default): the inputs of the banks.
  std::vector<cv::Mat> pyramid;
};

// The first step alone: the window resampled to input_size^2, depth mapped to [0, 1] (CV_32FC1).
// Training keeps these crops, augments them (rotation, scale, shift) and then builds the pyramid.
cv::Mat CropNormalizedDepth(const cv::Mat& depth, const HandCrop& crop, const PreprocessOptions& options);

// The second step: the levels of a normalised crop, each local-contrast normalised.
std::vector<cv::Mat> MakeInputPyramid(const cv::Mat& normalized_crop, const PreprocessOptions& options);

// Both steps. depth: CV_16UC1 millimetres (0 = no reading). center_uvd: the hand centre.
HandInput PreprocessHand(const cv::Mat& depth, const CameraIntrinsics& camera, const Eigen::Vector3d& center_uvd,
                         const PreprocessOptions& options = {});

// Local contrast normalisation of one CV_32FC1 image (above), into a new image.
cv::Mat LocalContrastNormalize(const cv::Mat& image, const PreprocessOptions& options);

}  // namespace handpose
