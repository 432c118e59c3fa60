#include "handpose/convnet/hand_crop.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

Eigen::Vector2d HandCrop::ImageToGrid(const Eigen::Vector2d& uv, int grid) const {
  const double scale = grid / side_px;
  return {(uv.x() - center_u) * scale + 0.5 * grid - 0.5, (uv.y() - center_v) * scale + 0.5 * grid - 0.5};
}

Eigen::Vector2d HandCrop::GridToImage(const Eigen::Vector2d& xy, int grid) const {
  const double scale = side_px / grid;
  return {center_u + (xy.x() + 0.5 - 0.5 * grid) * scale, center_v + (xy.y() + 0.5 - 0.5 * grid) * scale};
}

HandCrop MakeHandCrop(const CameraIntrinsics& camera, const Eigen::Vector3d& center_uvd,
                      const PreprocessOptions& options) {
  options.Check();
  CheckInput(center_uvd.allFinite() && center_uvd.z() > 0, "hand crop",
             "the hand centre needs finite u, v and a depth > 0");
  CheckInput(std::isfinite(camera.fx) && camera.fx > 0, "hand crop", "the camera needs fx > 0");
  HandCrop crop;
  crop.center_u = center_uvd.x();
  crop.center_v = center_uvd.y();
  crop.center_depth_mm = center_uvd.z();
  crop.side_px = options.crop_side_mm * camera.fx / center_uvd.z();
  crop.size = options.input_size;
  return crop;
}

}  // namespace handpose
