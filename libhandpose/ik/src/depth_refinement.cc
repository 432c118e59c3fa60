#include "handpose/ik/depth_refinement.h"

#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "handpose/core/error.h"
#include "handpose/ik/angle_bounds.h"
#include "handpose/model/reduced_pose.h"
#include "handpose/optim/dense_levenberg_marquardt.h"

namespace handpose {
namespace {

// distance (CV_32FC1) at (u, v), bilinear, the border's value beyond the image.
double Bilinear(const cv::Mat& distance, double u, double v) {
  u = std::clamp(u, 0.0, distance.cols - 1.001);
  v = std::clamp(v, 0.0, distance.rows - 1.001);
  const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
  const double a = u - u0, b = v - v0;
  const float* top = distance.ptr<float>(v0) + u0;
  const float* bottom = distance.ptr<float>(v0 + 1) + u0;
  return (1 - b) * ((1 - a) * top[0] + a * top[1]) + b * ((1 - a) * bottom[0] + a * bottom[1]);
}

double Saturate(double x, double tau) { return tau * x / std::sqrt(tau * tau + x * x); }

}  // namespace

void DepthRefinementOptions::Check() const {
  constexpr const char* context = "DepthRefinementOptions";
  CheckInput(std::isfinite(point_weight) && point_weight >= 0, context, "point_weight must be >= 0");
  CheckInput(std::isfinite(point_tolerance_mm) && point_tolerance_mm > 0, context, "point_tolerance_mm must be > 0");
  CheckInput(std::isfinite(silhouette_weight) && silhouette_weight >= 0, context, "silhouette_weight must be >= 0");
  CheckInput(std::isfinite(silhouette_tolerance_px) && silhouette_tolerance_px > 0, context,
             "silhouette_tolerance_px must be > 0");
  CheckInput(std::isfinite(outline_weight) && outline_weight >= 0, context, "outline_weight must be >= 0");
  CheckInput(outline_vertices >= 1, context, "outline_vertices must be >= 1");
  CheckInput(std::isfinite(outline_slack_px) && outline_slack_px >= 0, context, "outline_slack_px must be >= 0");
  CheckInput(std::isfinite(max_match_distance_mm) && max_match_distance_mm > 0, context,
             "max_match_distance_mm must be > 0");
  CheckInput(rounds >= 1, context, "rounds must be >= 1");
  CheckInput(iterations_per_round >= 1, context, "iterations_per_round must be >= 1");
  CheckInput(std::isfinite(min_scale) && std::isfinite(max_scale) && min_scale > 0 && min_scale <= max_scale,
             context, "the scale bounds must satisfy 0 < min_scale <= max_scale");
  CheckInput(std::isfinite(min_thickness_mm) && std::isfinite(max_thickness_mm) && min_thickness_mm > -10 &&
                 min_thickness_mm <= max_thickness_mm && max_thickness_mm < 10,
             context, "the thickness bounds must satisfy -10 < min_thickness_mm <= max_thickness_mm < 10");
}

DepthRefiner::DepthRefiner(const IkObjective& objective, const DepthRefinementOptions& options)
    : objective_(&objective), options_(options) {
  options_.Check();
  const SkinnedMesh& mesh = objective.model().mesh();
  strongest_joint_.resize(static_cast<std::size_t>(mesh.vertex_count()));
  for (std::size_t v = 0; v < strongest_joint_.size(); ++v) strongest_joint_[v] = mesh.influences[v].front().joint;
  triangles_ = Triangles(mesh);
  forearm_joint_ = mesh.skeleton.Find("carpals");
}

void DepthRefiner::MatchPoints(const std::vector<Eigen::Vector3f>& points, const PoseCoefficients& coefficients,
                               double scale, double thickness_mm) {
  const HandModel& model = objective_->model();
  model.PoseMesh(coefficients, scale, posed_, workspace_);
  // Vertex normals from the triangles' winding, and whether that winding points out of the hand in
  // this pose: the hand's frame may mirror the file's (a left hand from a right-hand mesh), and so
  // turn the winding inside out. The sign of the enclosed volume tells.
  normals_.setZero(3, posed_.cols());
  const Eigen::Vector3f centre = posed_.rowwise().mean();
  double volume = 0;
  for (Eigen::Index f = 0; f < triangles_.cols(); ++f) {
    const int a = triangles_(0, f), b = triangles_(1, f), c = triangles_(2, f);
    const Eigen::Vector3f area_normal = (posed_.col(b) - posed_.col(a)).cross(posed_.col(c) - posed_.col(a));
    volume += area_normal.dot(posed_.col(a) - centre);
    normals_.col(a) += area_normal;
    normals_.col(b) += area_normal;
    normals_.col(c) += area_normal;
  }
  const float outward = volume < 0 ? -1.0f : 1.0f;
  facing_.clear();
  for (Eigen::Index v = 0; v < posed_.cols(); ++v) {
    // The camera sits at the origin: a vertex faces it when its outward normal points against its position.
    if (outward * normals_.col(v).dot(posed_.col(v)) < 0) facing_.push_back(static_cast<int>(v));
  }
  // Vertex v, fixed in its strongest bone's frame at this pose (point left zero).
  const auto in_bone = [&](int v) {
    const int joint = strongest_joint_[static_cast<std::size_t>(v)];
    const RigidTransform<double>& bone = workspace_.joints[static_cast<std::size_t>(joint)];
    PointMatch vertex;
    vertex.point.setZero();
    vertex.joint = joint;
    vertex.local_position = bone.linear.inverse() * (posed_.col(v).cast<double>() - bone.translation);
    vertex.local_normal = (bone.linear.transpose() * (outward * normals_.col(v)).cast<double>()).normalized();
    return vertex;
  };
  // The surface the points are matched to: the posed mesh, each vertex moved by the thickness along
  // its outward normal.
  if (thickness_mm != 0) {
    surface_ = posed_;
    const float offset = static_cast<float>(scale * thickness_mm) * outward;
    for (int v : facing_) surface_.col(v) += offset * normals_.col(v).normalized();
  }
  const Eigen::Matrix3Xf& surface = thickness_mm != 0 ? surface_ : posed_;

  // The outline term's rim: facing vertices whose normal is within 60 degrees of square to their
  // line of sight, evenly thinned to at most outline_vertices.
  outline_.clear();
  if (options_.outline_weight > 0) {
    rim_.clear();
    for (int v : facing_) {
      const float cosine = outward * normals_.col(v).dot(posed_.col(v)) / (normals_.col(v).norm() * posed_.col(v).norm());
      if (cosine > -0.5f && strongest_joint_[static_cast<std::size_t>(v)] != forearm_joint_) rim_.push_back(v);
    }
    const std::size_t step = std::max<std::size_t>(1, (rim_.size() + options_.outline_vertices - 1) /
                                                          static_cast<std::size_t>(options_.outline_vertices));
    for (std::size_t i = 0; i < rim_.size(); i += step) outline_.push_back(in_bone(rim_[i]));
  }

  matches_.clear();
  const float max_squared = static_cast<float>(options_.max_match_distance_mm * options_.max_match_distance_mm);
  for (const Eigen::Vector3f& point : points) {
    float best = max_squared;
    int nearest = -1;
    for (int v : facing_) {
      const float squared = (surface.col(v) - point).squaredNorm();
      if (squared < best) {
        best = squared;
        nearest = v;
      }
    }
    if (nearest < 0) continue;
    PointMatch match = in_bone(nearest);
    match.point = point.cast<double>();
    matches_.push_back(match);
  }
}

void DepthRefiner::Residuals(const PoseCoefficients& coefficients, double scale, double thickness_mm,
                             const std::vector<IkTarget>& targets, const cv::Mat& silhouette_distance,
                             double point_scale, double* residuals) {
  objective_->Residuals(coefficients.data(), scale, targets, joints_, residuals);
  double* r = residuals + objective_->ResidualCount(targets.size());
  const double tau = options_.point_tolerance_mm;
  for (const PointMatch& match : matches_) {
    const RigidTransform<double>& bone = joints_[static_cast<std::size_t>(match.joint)];
    const Eigen::Vector3d position = bone * match.local_position;
    const Eigen::Vector3d normal = (bone.linear * match.local_normal).normalized();
    const double distance = normal.dot(position - match.point) + scale * thickness_mm;
    *r++ = point_scale * Saturate(distance, tau);
  }
  if (silhouette_distance.empty()) return;
  const std::vector<Keypoint>& keypoints = objective_->model().keypoints();
  const double silhouette_scale = std::sqrt(options_.silhouette_weight / static_cast<double>(keypoints.size()));
  for (const Keypoint& keypoint : keypoints) {
    *r++ = silhouette_scale * SilhouetteResidual(keypoint, joints_, silhouette_distance, scale, thickness_mm);
  }
  if (outline_.empty()) return;
  const CameraIntrinsics& camera = objective_->camera();
  const double outline_scale = std::sqrt(options_.outline_weight / static_cast<double>(outline_.size()));
  for (const PointMatch& vertex : outline_) {
    const RigidTransform<double>& bone = joints_[static_cast<std::size_t>(vertex.joint)];
    const Eigen::Vector3d normal = (bone.linear * vertex.local_normal).normalized();
    const Eigen::Vector3d p = bone * vertex.local_position + scale * thickness_mm * normal;
    const double z = std::max(p.z(), objective_->options().min_depth_mm);
    const double distance =
        Bilinear(silhouette_distance, camera.fx * p.x() / z + camera.cx, camera.fy * p.y() / z + camera.cy);
    *r++ = outline_scale * Saturate(std::max(0.0, distance - options_.outline_slack_px), options_.silhouette_tolerance_px);
  }
}

double DepthRefiner::SilhouetteResidual(const Keypoint& keypoint, const std::vector<RigidTransform<double>>& joints,
                                        const cv::Mat& silhouette_distance, double scale,
                                        double thickness_mm) const {
  const CameraIntrinsics& camera = objective_->camera();
  const Eigen::Vector3d p = joints[static_cast<std::size_t>(keypoint.joint)] * keypoint.local;
  const double z = std::max(p.z(), objective_->options().min_depth_mm);
  const double distance =
      Bilinear(silhouette_distance, camera.fx * p.x() / z + camera.cx, camera.fy * p.y() / z + camera.cy);
  const double radius_px = scale * std::max(0.0, keypoint.radius_mm + thickness_mm) * camera.fx / z;
  return Saturate(std::max(0.0, distance - radius_px), options_.silhouette_tolerance_px);
}

double DepthRefiner::SurfaceCost(const std::vector<Eigen::Vector3f>& points, const cv::Mat& silhouette_distance,
                                 const PoseCoefficients& coefficients, double scale, double thickness_mm) {
  if (points.empty()) return 0;
  MatchPoints(points, coefficients, scale, thickness_mm);
  const double tau = options_.point_tolerance_mm;
  double point_sum = tau * tau * static_cast<double>(points.size() - matches_.size());
  const HandModel& model = objective_->model();
  const std::vector<RigidTransform<double>>& joints = workspace_.joints;  // posed by the matching
  for (const PointMatch& match : matches_) {
    const RigidTransform<double>& bone = joints[static_cast<std::size_t>(match.joint)];
    const Eigen::Vector3d normal = (bone.linear * match.local_normal).normalized();
    const double distance =
        Saturate(normal.dot(bone * match.local_position - match.point) + scale * thickness_mm, tau);
    point_sum += distance * distance;
  }
  double cost = options_.point_weight * point_sum / static_cast<double>(points.size());
  if (silhouette_distance.empty() || options_.silhouette_weight <= 0) return cost;
  double silhouette_sum = 0;
  for (const Keypoint& keypoint : model.keypoints()) {
    const double r = SilhouetteResidual(keypoint, joints, silhouette_distance, scale, thickness_mm);
    silhouette_sum += r * r;
  }
  return cost + options_.silhouette_weight * silhouette_sum / static_cast<double>(model.keypoints().size());
}

DepthRefinementResult DepthRefiner::Refine(const std::vector<IkTarget>& targets,
                                           const std::vector<Eigen::Vector3f>& points,
                                           const cv::Mat& silhouette_distance, const PoseCoefficients& start,
                                           double scale, double thickness_mm) {
  const auto begin = std::chrono::steady_clock::now();
  CheckPoseCoefficients(start, "DepthRefiner start");
  CheckInput(std::isfinite(scale) && scale > 0, "DepthRefiner", "scale must be positive");
  CheckInput(std::isfinite(thickness_mm) && std::abs(thickness_mm) < 10, "DepthRefiner",
             "thickness_mm must lie in (-10, 10)");
  const bool silhouette = !silhouette_distance.empty() && options_.silhouette_weight > 0;
  if (silhouette) {
    const CameraIntrinsics& camera = objective_->camera();
    CheckInput(silhouette_distance.type() == CV_32FC1 && silhouette_distance.cols == camera.width &&
                   silhouette_distance.rows == camera.height,
               "DepthRefiner", "the silhouette distance must be CV_32FC1 of the camera's size");
  }
  const cv::Mat no_silhouette;
  const cv::Mat& distance = silhouette ? silhouette_distance : no_silhouette;
  DepthRefinementResult result;
  result.coefficients = ClampAnglesToBounds(start);
  result.scale = options_.fit_scale ? std::clamp(scale, options_.min_scale, options_.max_scale) : scale;
  result.thickness_mm = options_.fit_thickness
                            ? std::clamp(thickness_mm, options_.min_thickness_mm, options_.max_thickness_mm)
                            : thickness_mm;

  const bool rigid = options_.rigid;
  const bool reduced = options_.reduced && !rigid;
  Eigen::VectorXd lower, upper;
  AngleBoundsOfParameters(reduced, lower, upper);
  if (rigid) {  // position and orientation: unbounded
    lower = lower.head(coeff::kWristTheta).eval();
    upper = upper.head(coeff::kWristTheta).eval();
  }
  const Eigen::Index pose_parameters = lower.size();
  // After the pose: the scale, then the thickness, each where it is fitted.
  const Eigen::Index scale_index = pose_parameters;
  const Eigen::Index thickness_index = pose_parameters + (options_.fit_scale ? 1 : 0);
  const Eigen::Index parameters = thickness_index + (options_.fit_thickness ? 1 : 0);
  lower.conservativeResize(parameters);
  upper.conservativeResize(parameters);
  if (options_.fit_scale) {
    lower(scale_index) = options_.min_scale;
    upper(scale_index) = options_.max_scale;
  }
  if (options_.fit_thickness) {
    lower(thickness_index) = options_.min_thickness_mm;
    upper(thickness_index) = options_.max_thickness_mm;
  }
  DenseLevenbergMarquardtOptions lm;
  lm.max_iterations = options_.iterations_per_round;

  PoseCoefficients full = result.coefficients;
  for (int round = 0; round < options_.rounds; ++round) {
    MatchPoints(points, result.coefficients, result.scale, result.thickness_mm);
    result.matches = static_cast<int>(matches_.size());
    if (matches_.empty()) break;
    const double point_scale = std::sqrt(options_.point_weight / static_cast<double>(matches_.size()));
    const PoseCoefficients fixed = result.coefficients;
    Eigen::VectorXd x(lower.size());
    x.head(pose_parameters) = rigid     ? Eigen::VectorXd(fixed.head(coeff::kWristTheta))
                              : reduced ? Eigen::VectorXd(ReducePose(fixed))
                                        : Eigen::VectorXd(fixed);
    if (options_.fit_scale) x(scale_index) = result.scale;
    if (options_.fit_thickness) x(thickness_index) = result.thickness_mm;
    const auto residuals = [&](const Eigen::VectorXd& at, Eigen::VectorXd& out) {
      if (rigid) {
        full = fixed;
        full.head(coeff::kWristTheta) = at.head(coeff::kWristTheta);
      } else if (reduced) {
        ExpandReducedPose(at.data(), fixed, full.data());
      } else {
        full = at.head(kPoseCoefficientCount);
      }
      const double at_scale = options_.fit_scale ? at(scale_index) : result.scale;
      const double at_thickness = options_.fit_thickness ? at(thickness_index) : result.thickness_mm;
      Residuals(full, at_scale, at_thickness, targets, distance, point_scale, out.data());
    };
    const std::size_t silhouette_count = silhouette ? objective_->model().keypoints().size() + outline_.size() : 0;
    const int residual_count =
        objective_->ResidualCount(targets.size()) + static_cast<int>(matches_.size() + silhouette_count);
    result.iterations += MinimizeDenseLevenbergMarquardt(residuals, residual_count, x, lower, upper, lm);
    if (rigid) {
      result.coefficients.head(coeff::kWristTheta) = x.head(coeff::kWristTheta);
    } else {
      result.coefficients = reduced ? ExpandReducedPose(ReducedPose(x.head(pose_parameters)), fixed)
                                    : PoseCoefficients(x.head(pose_parameters));
    }
    if (options_.fit_scale) result.scale = x(scale_index);
    if (options_.fit_thickness) result.thickness_mm = x(thickness_index);
  }
  result.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
  return result;
}

}  // namespace handpose
