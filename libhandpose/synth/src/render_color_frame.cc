#include "handpose/synth/render_color_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"

namespace handpose {
namespace {

enum Surface : std::uint8_t { kNothing, kBackground, kArm, kHand };

// R, G, B in [0, 255] of a hue (degrees), saturation and value in [0, 1].
cv::Vec3f HsvToRgb(double hue, double saturation, double value) {
  hue = std::fmod(std::fmod(hue, 360.0) + 360.0, 360.0);
  const double c = value * saturation, x = c * (1 - std::abs(std::fmod(hue / 60, 2.0) - 1)), m = value - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue / 60)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  return cv::Vec3f(static_cast<float>((r + m) * 255), static_cast<float>((g + m) * 255), static_cast<float>((b + m) * 255));
}

cv::Vec3f ToFloat(const cv::Vec3b& c) { return cv::Vec3f(c[0], c[1], c[2]); }

// Hand, arm (grown from the hand over continuous depth, bounded in depth), other surfaces, nothing.
cv::Mat ClassifySurfaces(const cv::Mat& depth, const cv::Mat& hand_mask, const ColorFrameOptions& options, float& hand_far) {
  cv::Mat surface(depth.size(), CV_8UC1, cv::Scalar(kNothing));
  surface.setTo(kBackground, depth > 0);
  std::vector<cv::Point> queue;
  hand_far = 0;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float d = depth.at<float>(v, u);
      if (d > 0 && hand_mask.at<std::uint8_t>(v, u)) {
        surface.at<std::uint8_t>(v, u) = kHand;
        queue.emplace_back(u, v);
        hand_far = std::max(hand_far, d);
      }
    }
  }
  const float limit = hand_far + static_cast<float>(options.arm_depth_extent_mm);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const cv::Point p = queue[head];
    const float d = depth.at<float>(p);
    for (const cv::Point step : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
      const cv::Point q = p + step;
      if (q.x < 0 || q.y < 0 || q.x >= depth.cols || q.y >= depth.rows || surface.at<std::uint8_t>(q) != kBackground) continue;
      const float dq = depth.at<float>(q);
      if (dq > limit || std::abs(dq - d) >= options.arm_depth_step_mm) continue;
      surface.at<std::uint8_t>(q) = kArm;
      queue.push_back(q);
    }
  }
  return surface;
}

// Lambert shading from a light at the camera: |cos| of the angle between the surface's normal (from
// central differences of the back-projected depth, where continuous) and the view ray.
float Shading(const cv::Mat& depth, const CameraIntrinsics& camera, int u, int v, float step_mm) {
  const auto point = [&](int x, int y) {
    return Eigen::Vector3d(UvdToXyz(camera, Eigen::Vector3d(x, y, depth.at<float>(y, x))));
  };
  const float d = depth.at<float>(v, u);
  const auto neighbour = [&](int du, int dv) {
    const int x = std::clamp(u + du, 0, depth.cols - 1), y = std::clamp(v + dv, 0, depth.rows - 1);
    const float dn = depth.at<float>(y, x);
    return (dn > 0 && std::abs(dn - d) < step_mm) ? point(x, y) : point(u, v);
  };
  const Eigen::Vector3d du = neighbour(1, 0) - neighbour(-1, 0), dv = neighbour(0, 1) - neighbour(0, -1);
  const Eigen::Vector3d normal = du.cross(dv);
  if (normal.norm() < 1e-9) return 1;
  const Eigen::Vector3d ray = point(u, v).normalized();
  return static_cast<float>(std::abs(normal.normalized().dot(ray)));
}

// Fills runs of non-finite z along rows (or columns) from the farther end of each run.
void FillHoleRuns(cv::Mat& color, cv::Mat& z, bool columns) {
  const int lines = columns ? z.cols : z.rows, length = columns ? z.rows : z.cols;
  const auto at = [&](int line, int i) { return columns ? cv::Point(line, i) : cv::Point(i, line); };
  for (int line = 0; line < lines; ++line) {
    for (int i = 0; i < length;) {
      if (std::isfinite(z.at<float>(at(line, i)))) {
        ++i;
        continue;
      }
      int end = i;
      while (end < length && !std::isfinite(z.at<float>(at(line, end)))) ++end;
      const float before = i > 0 ? z.at<float>(at(line, i - 1)) : -1.0f;
      const float after = end < length ? z.at<float>(at(line, end)) : -1.0f;
      if (before >= 0 || after >= 0) {
        const cv::Point source = before >= after ? at(line, i - 1) : at(line, end);
        for (int k = i; k < end; ++k) {
          color.at<cv::Vec3f>(at(line, k)) = color.at<cv::Vec3f>(source);
          z.at<float>(at(line, k)) = z.at<float>(source);
        }
      }
      i = end;
    }
  }
}

}  // namespace

ColorFrameOptions ColorFrameOptions::Aligned() {
  ColorFrameOptions options;
  options.baseline_mm = 0;
  options.focal_scale = 1;
  options.registration_offset_px = cv::Point2d(0, 0);
  return options;
}

void ColorFrameOptions::Check() const {
  const auto finite = [](double x) { return std::isfinite(x); };
  CheckInput(finite(ambient) && ambient >= 0 && ambient <= 1, "ColorFrameOptions", "ambient must lie in [0, 1]");
  CheckInput(finite(noise_sigma) && noise_sigma >= 0, "ColorFrameOptions", "noise_sigma must be >= 0");
  CheckInput(background_cells_x >= 1 && background_cells_y >= 1, "ColorFrameOptions", "background cells must be >= 1");
  CheckInput(finite(red_exclusion_deg) && red_exclusion_deg >= 0 && red_exclusion_deg < 180, "ColorFrameOptions",
             "red_exclusion_deg must lie in [0, 180)");
  CheckInput(finite(distractor_depth_offset_mm) && distractor_depth_offset_mm >= 0 && finite(distractor_radius) &&
                 distractor_radius > 0 && distractor_radius < 1,
             "ColorFrameOptions", "the distractor needs a depth offset >= 0 and a radius in (0, 1)");
  CheckInput(finite(arm_depth_step_mm) && arm_depth_step_mm > 0 && finite(arm_depth_extent_mm) && arm_depth_extent_mm >= 0,
             "ColorFrameOptions", "the arm needs a positive depth step and an extent >= 0");
  CheckInput(finite(baseline_mm) && finite(focal_scale) && focal_scale > 0 && finite(registration_depth_mm) &&
                 registration_depth_mm > 0 && finite(registration_offset_px.x) && finite(registration_offset_px.y),
             "ColorFrameOptions", "the colour camera needs a finite baseline, a positive focal scale and registration depth");
}

cv::Mat RenderColorFrame(const cv::Mat& depth_in, const cv::Mat& hand_mask, const CameraIntrinsics& camera,
                         const ColorFrameOptions& options, Rng& rng) {
  options.Check();
  camera.Check();
  CheckInput(!depth_in.empty() && (depth_in.type() == CV_32FC1 || depth_in.type() == CV_16UC1), "RenderColorFrame",
             "depth must be a non-empty CV_32FC1 or CV_16UC1 image (mm)");
  CheckInput(depth_in.cols == camera.width && depth_in.rows == camera.height, "RenderColorFrame",
             "depth must have the camera's size");
  CheckInput(hand_mask.type() == CV_8UC1 && hand_mask.size() == depth_in.size(), "RenderColorFrame",
             "hand_mask must be CV_8UC1 of the depth's size");
  cv::Mat depth;
  depth_in.convertTo(depth, CV_32F);
  float hand_far = 0;
  const cv::Mat surface = ClassifySurfaces(depth, hand_mask, options, hand_far);

  // The background patchwork, attached to the surfaces (it moves with them in the warp).
  cv::Mat cells(options.background_cells_y, options.background_cells_x, CV_32FC3);
  for (int y = 0; y < cells.rows; ++y) {
    for (int x = 0; x < cells.cols; ++x) {
      const double hue = rng.Uniform(options.red_exclusion_deg, 360 - options.red_exclusion_deg);
      // One draw a statement, value first: the order of a call's arguments is the compiler's.
      const double value = rng.Uniform(0.35, 0.95);
      const double saturation = rng.Uniform(0.1, 0.7);
      cells.at<cv::Vec3f>(y, x) = HsvToRgb(hue, saturation, value);
    }
  }
  cv::Mat albedo;
  cv::resize(cells, albedo, depth.size(), 0, 0, cv::INTER_NEAREST);
  const float paint_gain = static_cast<float>(rng.Uniform(0.85, 1.1));
  const cv::Vec3f paint = ToFloat(options.paint_rgb) * paint_gain, skin = ToFloat(options.skin_rgb);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const std::uint8_t s = surface.at<std::uint8_t>(v, u);
      if (s == kHand) albedo.at<cv::Vec3f>(v, u) = paint;
      if (s == kArm) albedo.at<cv::Vec3f>(v, u) = skin;
    }
  }
  // The distractor: a red-ish disc centred on a far background pixel, painted on background only.
  if (options.distractor) {
    std::vector<cv::Point> far;
    const float far_limit = hand_far + static_cast<float>(options.distractor_depth_offset_mm);
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        if (surface.at<std::uint8_t>(v, u) == kBackground && depth.at<float>(v, u) > far_limit) far.emplace_back(u, v);
      }
    }
    if (!far.empty()) {
      const cv::Point centre = far[static_cast<std::size_t>(rng.UniformIndex(far.size()))];
      const int radius = std::max(1, static_cast<int>(std::lround(options.distractor_radius * depth.cols)));
      const double value = rng.Uniform(0.6, 0.85);  // one draw a statement, last argument first
      const double saturation = rng.Uniform(0.75, 0.9);
      const double hue = rng.Uniform(-8, 8);
      const cv::Vec3f red = HsvToRgb(hue, saturation, value);
      cv::Mat disc(depth.size(), CV_8UC1, cv::Scalar(0));
      cv::circle(disc, centre, radius, cv::Scalar(255), cv::FILLED);
      albedo.setTo(cv::Scalar(red[0], red[1], red[2]), disc & (surface == kBackground));
    }
  }

  // Shaded colour of every depth pixel, warped into the registered colour image with a z-buffer.
  const double s = options.focal_scale, b = options.baseline_mm, d0 = options.registration_depth_mm;
  const float ambient = static_cast<float>(options.ambient);
  cv::Mat warped(depth.size(), CV_32FC3, cv::Scalar(0, 0, 0));
  cv::Mat z(depth.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  const float nothing_z = std::numeric_limits<float>::max();  // no surface: infinitely far, no parallax
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float d = depth.at<float>(v, u);
      const float shade = d > 0 ? ambient + (1 - ambient) * Shading(depth, camera, u, v, static_cast<float>(options.arm_depth_step_mm))
                                : ambient;
      const double parallax = d > 0 ? s / d : 0.0;
      const double ur = camera.cx + s * (u - camera.cx) + camera.fx * b * (1 / d0 - parallax) + options.registration_offset_px.x;
      const double vr = camera.cy + s * (v - camera.cy) + options.registration_offset_px.y;
      const int x = static_cast<int>(std::lround(ur)), y = static_cast<int>(std::lround(vr));
      if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
      const float zu = d > 0 ? d : nothing_z;
      if (zu >= z.at<float>(y, x)) continue;
      z.at<float>(y, x) = zu;
      warped.at<cv::Vec3f>(y, x) = albedo.at<cv::Vec3f>(v, u) * shade;
    }
  }
  // Holes (disocclusions, and gaps where the scale stretches): each run of holes along a row takes
  // the farther of its two ends, which is what a disocclusion reveals; then runs along columns.
  FillHoleRuns(warped, z, false);
  FillHoleRuns(warped, z, true);
  cv::Mat rgb(depth.size(), CV_8UC3);
  const double sigma = options.noise_sigma;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      cv::Vec3f c = std::isfinite(z.at<float>(v, u)) ? warped.at<cv::Vec3f>(v, u) : albedo.at<cv::Vec3f>(v, u) * ambient;
      cv::Vec3b& out = rgb.at<cv::Vec3b>(v, u);
      for (int k = 0; k < 3; ++k) out[k] = cv::saturate_cast<std::uint8_t>(c[k] + sigma * rng.Normal());
    }
  }
  return rgb;
}

}  // namespace handpose
