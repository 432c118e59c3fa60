#include "testing/reference_rasterizer.h"

#include <algorithm>
#include <cmath>

namespace handpose::testing {

cv::Mat RasterizeDepth(const Eigen::Matrix3Xf& vertices, const Eigen::Matrix3Xi& triangles, const CameraIntrinsics& camera) {
  cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(0));
  for (Eigen::Index t = 0; t < triangles.cols(); ++t) {
    Eigen::Vector2d p[3];
    double z[3];
    bool in_front = true;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d v = vertices.col(triangles(c, t)).cast<double>();
      in_front = in_front && v.z() > 1;
      z[c] = v.z();
      p[c] = Eigen::Vector2d(camera.fx * v.x() / v.z() + camera.cx, camera.fy * v.y() / v.z() + camera.cy);
    }
    if (!in_front) continue;
    const double area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[2] - p[0]).x() * (p[1] - p[0]).y();
    if (std::abs(area) < 1e-12) continue;
    const int u0 = std::max(0, static_cast<int>(std::ceil(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int u1 = std::min(camera.width - 1, static_cast<int>(std::floor(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int v0 = std::max(0, static_cast<int>(std::ceil(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int v1 = std::min(camera.height - 1, static_cast<int>(std::floor(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector2d q(u, v);
        const double w0 = ((p[1] - q).x() * (p[2] - q).y() - (p[2] - q).x() * (p[1] - q).y()) / area;
        const double w1 = ((p[2] - q).x() * (p[0] - q).y() - (p[0] - q).x() * (p[2] - q).y()) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double inverse_z = w0 / z[0] + w1 / z[1] + w2 / z[2];
        const auto d = static_cast<float>(1.0 / inverse_z);
        float& pixel = depth.at<float>(v, u);
        if (pixel == 0 || d < pixel) pixel = d;
      }
    }
  }
  return depth;
}

}  // namespace handpose::testing
