#include "handpose/synth/sensor_model.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// Pixels of surfaces narrower than thin_width_px. The width of the surface at a pixel is its shortest
// run through the pixel along rows, columns and both diagonals (diagonal steps count sqrt(2)), a run
// being pixels with depth and no jump over edge_jump_mm between neighbours.
cv::Mat ThinSurfaces(const cv::Mat& depth, const SensorModelOptions& options) {
  cv::Mat thin(depth.size(), CV_8UC1, cv::Scalar(0));
  if (options.thin_width_px <= 0 || options.thin_dropout <= 0) return thin;
  const int rows = depth.rows, cols = depth.cols;
  const auto jump = static_cast<float>(options.edge_jump_mm);
  auto connected = [&](int u0, int v0, int u1, int v1) {
    if (u1 < 0 || v1 < 0 || u1 >= cols || v1 >= rows) return false;
    const float a = depth.at<float>(v0, u0), b = depth.at<float>(v1, u1);
    return a > 0 && b > 0 && std::abs(a - b) <= jump;
  };
  cv::Mat width(depth.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::max()));
  cv::Mat forward(depth.size(), CV_32FC1), backward(depth.size(), CV_32FC1);
  // Directions with dv >= 0: rows are visited top-down (forward) so a pixel's predecessor is done.
  const int directions[4][2] = {{1, 0}, {0, 1}, {1, 1}, {-1, 1}};
  for (const auto& [du, dv] : directions) {
    const float step = (du != 0 && dv != 0) ? 1.41421356f : 1.0f;
    for (int pass = 0; pass < 2; ++pass) {
      const int sign = pass == 0 ? 1 : -1;  // forward: predecessor at x - d; backward: at x + d
      cv::Mat& run = pass == 0 ? forward : backward;
      for (int i = 0; i < rows; ++i) {
        const int v = pass == 0 ? i : rows - 1 - i;
        for (int j = 0; j < cols; ++j) {
          // Visit u so that the predecessor (u - sign du) comes first.
          const int u = (sign * du >= 0) ? j : cols - 1 - j;
          const int pu = u - sign * du, pv = v - sign * dv;
          run.at<float>(v, u) = connected(u, v, pu, pv) ? run.at<float>(pv, pu) + 1.0f : 1.0f;
        }
      }
    }
    for (int v = 0; v < rows; ++v) {
      for (int u = 0; u < cols; ++u) {
        float& w = width.at<float>(v, u);
        w = std::min(w, step * (forward.at<float>(v, u) + backward.at<float>(v, u) - 1.0f));
      }
    }
  }
  const auto limit = static_cast<float>(options.thin_width_px);
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      if (depth.at<float>(v, u) > 0 && width.at<float>(v, u) < limit) thin.at<std::uint8_t>(v, u) = 255;
    }
  }
  return thin;
}

}  // namespace

void SensorModelOptions::Check() const {
  CheckInput(baseline_mm > 0 && disparity_step_px > 0 && noise_at_1m_mm >= 0, "SensorModelOptions",
             "baseline and disparity step must be positive, noise >= 0");
  CheckInput(edge_dropout >= 0 && edge_dropout <= 1, "SensorModelOptions", "edge_dropout must lie in [0, 1]");
  CheckInput(grazing_angle_degrees > 0 && grazing_angle_degrees <= 90, "SensorModelOptions",
             "grazing_angle_degrees must lie in (0, 90]");
  CheckInput(thin_width_px >= 0 && thin_dropout >= 0 && thin_dropout <= 1, "SensorModelOptions",
             "thin_width_px must be >= 0 and thin_dropout in [0, 1]");
  CheckInput(max_range_mm > 0 && edge_jump_mm > 0, "SensorModelOptions", "ranges must be positive");
}

cv::Mat ProjectorShadow(const cv::Mat& depth, const cv::Mat& projector_depth, const CameraIntrinsics& camera,
                        double baseline_mm) {
  CheckInput(depth.type() == CV_32FC1 && projector_depth.type() == CV_32FC1 && depth.size() == projector_depth.size(),
             "ProjectorShadow", "depth maps must be CV_32FC1 of one size");
  cv::Mat shadow(depth.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (z <= 0) continue;
      // The point in the projector's frame (shifted by the baseline along x), then its pixel.
      const double x = (u - camera.cx) * z / camera.fx - baseline_mm;
      const int pu = static_cast<int>(std::lround(camera.fx * x / z + camera.cx));
      if (pu < 0 || pu >= depth.cols) continue;
      const float seen = projector_depth.at<float>(v, pu);
      if (seen > 0 && seen < z - 15.0f) shadow.at<std::uint8_t>(v, u) = 255;
    }
  }
  return shadow;
}

cv::Mat ApplySensorModel(const cv::Mat& depth, const cv::Mat& projector_shadow, const cv::Mat& hand_mask,
                         const CameraIntrinsics& camera, const SensorModelOptions& options, Rng& rng) {
  options.Check();
  CheckInput(depth.type() == CV_32FC1, "ApplySensorModel", "depth must be CV_32FC1 millimetres");
  CheckInput(projector_shadow.empty() || (projector_shadow.type() == CV_8UC1 && projector_shadow.size() == depth.size()),
             "ApplySensorModel", "projector_shadow must be CV_8UC1 of the depth's size");
  CheckInput(hand_mask.empty() || (hand_mask.type() == CV_8UC1 && hand_mask.size() == depth.size()), "ApplySensorModel",
             "hand_mask must be CV_8UC1 of the depth's size");
  const double focal_baseline = camera.fx * options.baseline_mm;
  const double cos_grazing = std::cos(options.grazing_angle_degrees * 3.14159265358979 / 180.0);
  const cv::Mat thin = ThinSurfaces(depth, options);
  cv::Mat out(depth.size(), CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (z <= 0 || z > options.max_range_mm) continue;
      if (!projector_shadow.empty() && projector_shadow.at<std::uint8_t>(v, u)) continue;
      if (options.zero_background && !hand_mask.empty() && !hand_mask.at<std::uint8_t>(v, u)) continue;
      // Depth jumps and grazing surfaces, from the 4-neighbourhood.
      bool edge = false;
      float dz_du = 0, dz_dv = 0;
      if (u > 0 && u + 1 < depth.cols && v > 0 && v + 1 < depth.rows) {
        const float left = depth.at<float>(v, u - 1), right = depth.at<float>(v, u + 1);
        const float up = depth.at<float>(v - 1, u), down = depth.at<float>(v + 1, u);
        for (float n : {left, right, up, down}) edge = edge || n <= 0 || std::abs(n - z) > options.edge_jump_mm;
        dz_du = 0.5f * (right - left);
        dz_dv = 0.5f * (down - up);
      } else {
        edge = true;
      }
      // Draw both random numbers for every pixel, so the stream does not depend on the scene.
      const double dropout_draw = rng.Uniform();
      const double noise_draw = rng.Normal();
      const double thin_draw = rng.Uniform();
      if (edge && dropout_draw < options.edge_dropout) continue;
      if (thin.at<std::uint8_t>(v, u) && thin_draw < options.thin_dropout) continue;
      if (!edge) {
        // Surface normal from the depth gradient; cosine of the angle to the viewing ray.
        const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
        const Eigen::Vector3d tangent_u(z / camera.fx + ray.x() * dz_du, ray.y() * dz_du, dz_du);
        const Eigen::Vector3d tangent_v(ray.x() * dz_dv, z / camera.fy + ray.y() * dz_dv, dz_dv);
        const Eigen::Vector3d normal = tangent_u.cross(tangent_v).normalized();
        if (std::abs(normal.dot(ray.normalized())) < cos_grazing) continue;
      }
      // Noise and disparity quantisation.
      const double noisy = z + noise_draw * options.noise_at_1m_mm * (z / 1000.0) * (z / 1000.0);
      const double disparity = std::round(focal_baseline / noisy / options.disparity_step_px) * options.disparity_step_px;
      if (disparity <= 0) continue;
      const double reported = focal_baseline / disparity;
      out.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::clamp(std::lround(reported), 0L, 65535L));
    }
  }
  return out;
}

}  // namespace handpose
