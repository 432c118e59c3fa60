// The square window of a depth image that the network sees, and the maps between its three
// coordinate systems: image pixels (u, v), crop pixels (x, y) of the size x size network input, and
// heat-map pixels of the heatmap_size x heatmap_size outputs, which cover the same square. Pixel
// centres are at integers in all three (the handpose convention): the crop's pixel x covers image
// u in [u0 + x s, u0 + (x + 1) s) with s = side_px / size.
#pragma once

#include <Eigen/Core>

#include "handpose/convnet/preprocess_options.h"
#include "handpose/core/camera.h"

namespace handpose {

struct HandCrop {
  // Centre of the window in image pixels and the hand's depth there (mm).
  double center_u = 0, center_v = 0, center_depth_mm = 0;
  // Side of the window in image pixels.
  double side_px = 1;
  // Side of the crop in pixels (the finest network input).
  int size = 96;

  Eigen::Vector2d ImageToCrop(const Eigen::Vector2d& uv) const { return ImageToGrid(uv, size); }
  Eigen::Vector2d CropToImage(const Eigen::Vector2d& xy) const { return GridToImage(xy, size); }
  // The same window divided into grid x grid pixels (e.g. 18 for the heat maps).
  Eigen::Vector2d ImageToGrid(const Eigen::Vector2d& uv, int grid) const;
  Eigen::Vector2d GridToImage(const Eigen::Vector2d& xy, int grid) const;
};

// The window around the hand centre (u, v, d mm): side crop_side_mm * fx / d pixels. d must be > 0.
HandCrop MakeHandCrop(const CameraIntrinsics& camera, const Eigen::Vector3d& center_uvd,
                      const PreprocessOptions& options);

}  // namespace handpose
