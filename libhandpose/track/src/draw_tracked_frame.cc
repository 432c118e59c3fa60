#include "handpose/track/draw_tracked_frame.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "handpose/core/draw_depth_preview.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

// The maximum over the heat maps, resampled onto the crop window of the image and colour-mapped
// where it is above a tenth of its peak.
void DrawHeatmaps(const TrackedFrameOverlay& overlay, cv::Mat& picture) {
  const int size = overlay.heatmap_size;
  const std::size_t map_values = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  CheckInput(size > 0 && overlay.heatmaps.size() % map_values == 0, "DrawTrackedFrame",
             "heat maps must be whole heatmap_size x heatmap_size maps");
  cv::Mat combined(size, size, CV_32FC1, cv::Scalar(0));
  for (std::size_t offset = 0; offset < overlay.heatmaps.size(); offset += map_values) {
    const cv::Mat map(size, size, CV_32FC1, const_cast<float*>(overlay.heatmaps.data() + offset));
    cv::max(combined, map, combined);
  }
  double peak = 0;
  cv::minMaxLoc(combined, nullptr, &peak);
  if (peak <= 0) return;
  // Heat-map pixel centre x lies at image u = GridToImage(x): an affine map from map to image pixels.
  const Eigen::Vector2d first_centre = overlay.crop.GridToImage(Eigen::Vector2d(0, 0), size);
  const double scale = overlay.crop.side_px / size;
  const cv::Mat to_image = (cv::Mat_<double>(2, 3) << scale, 0, first_centre.x(), 0, scale, first_centre.y());
  cv::Mat upsampled;
  cv::warpAffine(combined / peak, upsampled, to_image, picture.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  // Only the crop window shows the maps.
  const Eigen::Vector2d corner = overlay.crop.GridToImage(Eigen::Vector2d(-0.5, -0.5), size);
  cv::Mat window(picture.size(), CV_8UC1, cv::Scalar(0));
  cv::rectangle(window, cv::Point2d(corner.x(), corner.y()),
                cv::Point2d(corner.x() + overlay.crop.side_px - 1, corner.y() + overlay.crop.side_px - 1), cv::Scalar(255),
                cv::FILLED);
  upsampled.setTo(0, window == 0);
  cv::Mat levels;
  upsampled.convertTo(levels, CV_8U, 255.0);
  cv::Mat colours;
  cv::applyColorMap(levels, colours, cv::COLORMAP_JET);
  cv::Mat blended;
  cv::addWeighted(picture, 0.45, colours, 0.55, 0, blended);
  blended.copyTo(picture, upsampled > 0.1);
  const Eigen::Vector2d far_corner = corner + Eigen::Vector2d::Constant(overlay.crop.side_px);
  cv::rectangle(picture, cv::Point2d(corner.x(), corner.y()), cv::Point2d(far_corner.x(), far_corner.y()),
                cv::Scalar(255, 255, 0), 1);
}

// The mesh's triangles projected, far first (painter's order), shaded by how squarely they face the
// camera, blended half-transparently over the picture.
void DrawMesh(const TrackedFrameOverlay& overlay, const CameraIntrinsics& camera, cv::Mat& picture) {
  const Eigen::Matrix3Xf& p = overlay.mesh_positions;
  const Eigen::Matrix3Xi& t = overlay.triangles;
  CheckInput(t.size() == 0 || (t.minCoeff() >= 0 && t.maxCoeff() < p.cols()), "DrawTrackedFrame",
             "triangle indices out of the mesh's range");
  std::vector<float> depth(static_cast<std::size_t>(t.cols()));
  for (Eigen::Index i = 0; i < t.cols(); ++i) {
    depth[static_cast<std::size_t>(i)] = p(2, t(0, i)) + p(2, t(1, i)) + p(2, t(2, i));
  }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(t.cols()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return depth[static_cast<std::size_t>(a)] > depth[static_cast<std::size_t>(b)];
  });
  cv::Mat layer = picture.clone();
  cv::Mat covered(picture.size(), CV_8UC1, cv::Scalar(0));
  for (const Eigen::Index i : order) {
    cv::Point corners[3];
    bool in_front = true;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d xyz = p.col(t(k, i)).cast<double>();
      if (xyz.z() <= 1) in_front = false;
      const Eigen::Vector3d uvd = XyzToUvd(camera, xyz.z() > 1 ? xyz : Eigen::Vector3d(0, 0, 1));
      corners[k] = cv::Point(static_cast<int>(std::lround(uvd.x())), static_cast<int>(std::lround(uvd.y())));
    }
    if (!in_front) continue;
    const Eigen::Vector3f a = p.col(t(0, i)), b = p.col(t(1, i)), c = p.col(t(2, i));
    const Eigen::Vector3f normal = (b - a).cross(c - a).normalized();
    const Eigen::Vector3f to_camera = -((a + b + c) / 3.0f).normalized();
    const double facing = std::abs(static_cast<double>(normal.dot(to_camera)));
    const double shade = 60 + 195 * facing;
    cv::fillConvexPoly(layer, corners, 3, cv::Scalar(shade * 0.55, shade * 0.8, shade), cv::LINE_AA);
    cv::fillConvexPoly(covered, corners, 3, cv::Scalar(255));
  }
  cv::Mat blended;
  cv::addWeighted(picture, 0.4, layer, 0.6, 0, blended);
  blended.copyTo(picture, covered);
}

}  // namespace

cv::Mat DrawTrackedFrame(const cv::Mat& depth, const cv::Mat& mask, const CameraIntrinsics& camera,
                         const TrackedFrameOverlay& overlay) {
  return DrawTrackedFrame(depth, mask, camera, std::span<const TrackedFrameOverlay>(&overlay, 1));
}

cv::Mat DrawTrackedFrame(const cv::Mat& depth, const cv::Mat& mask, const CameraIntrinsics& camera,
                         std::span<const TrackedFrameOverlay> overlays) {
  cv::Mat picture = DrawDepthPreview(depth, mask, JointFrame(0, 3));
  for (const TrackedFrameOverlay& overlay : overlays) {
    if (!overlay.heatmaps.empty()) DrawHeatmaps(overlay, picture);
  }
  for (const TrackedFrameOverlay& overlay : overlays) {
    if (overlay.triangles.cols() > 0) DrawMesh(overlay, camera, picture);
    for (Eigen::Index j = 0; j < overlay.keypoints.rows(); ++j) {
      const cv::Point2d point(overlay.keypoints(j, 0), overlay.keypoints(j, 1));
      cv::circle(picture, point, 3, cv::Scalar(255, 255, 255), -1, cv::LINE_AA);
      cv::circle(picture, point, 2, cv::Scalar(40, 40, 230), -1, cv::LINE_AA);
    }
  }
  return picture;
}

}  // namespace handpose
