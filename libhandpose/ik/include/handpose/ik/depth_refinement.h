// DepthRefiner: pulls the IK's pose onto the hand's observed depth pixels, a step beyond the paper,
// whose IK sees only the 14 keypoints of the heat maps. Where the heat maps contradict each other
// (a hand seen edge-on, fingers as strips) no pose fits all 14, and the observed surface is what
// still says where the hand is. This is articulated ICP with the keypoint targets kept:
//   repeat `rounds` times:
//     pose the mesh, match every observed point p to its nearest camera-facing vertex (within
//     max_match_distance_mm), and fix that vertex's position and normal in its strongest bone's frame;
//     run `iterations_per_round` steps of the dense LM on
//       sum_i c_i |r_i(C)|^2                                   (the IK objective's keypoint residuals)
//     + (point_weight / matches) sum_p rho(n_p(C) . (x_p(C) - p))^2   (point-to-plane, mm)
//     + (silhouette_weight / K) sum_k rho_s(max(0, D(project(x_k(C))) - r_k))^2   (K keypoints, px)
//     + (outline_weight / M) sum_m rho_s(max(0, D(project(y_m(C))) - slack))^2   (M rim vertices, px)
// with rho(x) = tau x / sqrt(tau^2 + x^2) (tau = point_tolerance_mm): a point the model cannot
// explain (a forest error, the forearm) stops pulling beyond ~tau. D is the image distance to the
// nearest hand pixel of the mask (0 inside it) and r_k the image radius of keypoint k's sphere, so the
// second term keeps the model's joints on the hand's silhouette, where the first, which only asks the model to explain what is seen, lets a
// finger stray into empty space; rho_s saturates at silhouette_tolerance_px (an occluded finger). The
// third keeps the model's outline inside the mask: y_m are camera-facing vertices seen at a grazing
// angle (the rim of the model's silhouette), matched and moved with their bones as the points are;
// without it nothing stops a model wider than the hand, and a free thickness grows to explain a
// depth offset instead of the hand's width. Matching to the posed mesh and then
// moving the matched vertices rigidly with one bone is exact at the matching pose and a close
// approximation near it; the next round matches again. Parameters: the 23-DOF reduction or all 42
// coefficients, angles held within their bounds, or (rigid) the position and orientation alone, the
// articulation held at the start's; the scale is fixed unless fit_scale, which makes it one more
// parameter: the observed surface and silhouette say how large the hand is far better than 14
// keypoints whose depth is read at the skin (the tracker's per-user scale, hand_tracker.h). A surface
// thickness t (mm at scale 1, hand_shape.h) moves every vertex t along its normal, as ThickenHandMesh
// does, and every sphere's radius by t: the point residual becomes n_p . (x_p - p) + scale t, the
// silhouette radius scale (r_k + t); fit_thickness makes t a parameter too (the tracker's per-user
// thickness).
//
// Buffers are kept between calls: refining a frame allocates only what the LM itself does.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "handpose/ik/ik_objective.h"
#include "handpose/model/hand_model.h"

namespace handpose {

struct DepthRefinementOptions {
  // Total weight of the point term, shared by the matched points: their mean squared distance (mm^2)
  // weighs as much as point_weight keypoints' squared image residuals (px^2). 0 turns the refinement
  // off. >= 0.
  double point_weight = 0;
  // tau of rho above (mm). > 0.
  double point_tolerance_mm = 10;
  // Weight of the silhouette term, shared by the model's keypoints, and its rho's tau (px). >= 0, > 0.
  double silhouette_weight = 0;
  double silhouette_tolerance_px = 10;
  // Weight of the outline term, shared by at most outline_vertices rim vertices (needs the silhouette
  // distance, as the silhouette term). >= 0; 0: none.
  double outline_weight = 0;
  int outline_vertices = 96;
  // A rim vertex pays only beyond this distance outside the mask (px): a mask sampled at a stride
  // loses up to a block of the hand's edge. >= 0.
  double outline_slack_px = 0;
  // A point further than this from every camera-facing vertex of the posed mesh gets no match (mm). > 0.
  double max_match_distance_mm = 30;
  // Rounds of matching, and LM iterations within a round. >= 1.
  int rounds = 3;
  int iterations_per_round = 3;
  // Refine the 23-DOF reduction (the IK's) or all 42 coefficients.
  bool reduced = true;
  // Move the position and orientation only (6 values; `reduced` is then ignored): the hand as a rigid
  // body of the start's articulation, for frames whose keypoints are not to be trusted.
  bool rigid = false;
  // Fit the model's scale too, within [min_scale, max_scale] (DepthRefinementResult::scale).
  bool fit_scale = false;
  double min_scale = 0.7;
  double max_scale = 1.4;
  // Fit the surface's thickness too, within [min_thickness_mm, max_thickness_mm]
  // (DepthRefinementResult::thickness_mm), mm at scale 1; within (-10, 10) as HandShape's.
  bool fit_thickness = false;
  double min_thickness_mm = -4;
  double max_thickness_mm = 8;

  bool enabled() const { return point_weight > 0; }
  void Check() const;
};

struct DepthRefinementResult {
  PoseCoefficients coefficients = PoseCoefficients::Zero();
  // The scale: the one given, or the fitted one (fit_scale).
  double scale = 1;
  // The thickness: the one given, or the fitted one (fit_thickness).
  double thickness_mm = 0;
  // Points matched in the last round, LM iterations run, and the wall-clock time (ms).
  int matches = 0;
  int iterations = 0;
  double ms = 0;
};

class DepthRefiner {
 public:
  // The objective (and its model) must outlive the refiner.
  DepthRefiner(const IkObjective& objective, const DepthRefinementOptions& options);

  const DepthRefinementOptions& options() const { return options_; }

  // The pose refined from start (angles clamped into their bounds first) against the keypoint targets,
  // the observed points (camera frame, mm) and, where silhouette_distance is not empty (CV_32FC1 of
  // the camera's size, px), the silhouette; the model at scale with its surface thickness_mm thicker.
  // Returns start, clamped, when no point finds a match.
  DepthRefinementResult Refine(const std::vector<IkTarget>& targets, const std::vector<Eigen::Vector3f>& points,
                               const cv::Mat& silhouette_distance, const PoseCoefficients& start, double scale,
                               double thickness_mm = 0);

  // How badly the pose explains the observed surface: the data terms above at coefficients, without
  // the keypoint targets, each normalised as in the objective,
  //   point_weight mean_p rho(n_p . (x_p - p))^2 + silhouette_weight mean_k rho_s(...)^2,
  // where a point that finds no match counts as fully saturated (tau^2): a pose that leaves part
  // of the hand unexplained pays for it. Comparable between poses of one frame (the same points and
  // silhouette), not between frames. 0 when there are no points.
  double SurfaceCost(const std::vector<Eigen::Vector3f>& points, const cv::Mat& silhouette_distance,
                     const PoseCoefficients& coefficients, double scale, double thickness_mm = 0);

 private:
  struct PointMatch {
    Eigen::Vector3d point;           // observed, camera frame
    int joint = 0;                   // the matched vertex's strongest bone
    Eigen::Vector3d local_position;  // the vertex of the model (without the thickness) in that bone's frame
    Eigen::Vector3d local_normal;    // its outward normal there (unit at scale 1)
  };

  // Matches points to the mesh posed at coefficients, its surface thickness_mm thicker; fills matches_.
  void MatchPoints(const std::vector<Eigen::Vector3f>& points, const PoseCoefficients& coefficients, double scale,
                   double thickness_mm);
  // The keypoint residuals, then one residual a match.
  void Residuals(const PoseCoefficients& coefficients, double scale, double thickness_mm,
                 const std::vector<IkTarget>& targets, const cv::Mat& silhouette_distance, double point_scale,
                 double* residuals);
  // rho_s of the keypoint's distance outside the silhouette (px), the joints posed.
  double SilhouetteResidual(const Keypoint& keypoint, const std::vector<RigidTransform<double>>& joints,
                            const cv::Mat& silhouette_distance, double scale, double thickness_mm) const;

  const IkObjective* objective_;
  DepthRefinementOptions options_;
  std::vector<int> strongest_joint_;  // a vertex's strongest bone
  Eigen::Matrix3Xi triangles_;
  HandModel::PoseWorkspace workspace_;
  Eigen::Matrix3Xf posed_;
  Eigen::Matrix3Xf normals_;
  Eigen::Matrix3Xf surface_;  // posed_ moved by the thickness: what points are matched to
  std::vector<int> facing_;  // vertices facing the camera
  std::vector<int> rim_;     // of them, those seen at a grazing angle, the forearm stub's left out
  int forearm_joint_ = -1;   // the rigs' forearm stub ("carpals"), which the mask does not hold
  std::vector<PointMatch> matches_;
  std::vector<PointMatch> outline_;  // the rim vertices of the outline term (point unused)
  std::vector<RigidTransform<double>> joints_;
};

}  // namespace handpose
