// From heat maps to sub-pixel keypoint positions (paper section 6). For each map: values under a
// threshold are clamped to zero, the rest normalised to sum 1; the connected regions that remain
// are the map's lobes (8-connected). The lobe around the maximum is kept (a map can be multi-modal
// when the network hesitates between two places) and a 2D Gaussian
//   g(x, y) = a exp(-(x - u)^2 / (2 s_u^2) - (y - v)^2 / (2 s_v^2))
// is fitted to it by Levenberg-Marquardt (Ceres) over the lobe's pixels (optionally also the pixels
// of its bounding box grown by a margin, read as 0; the clamped tails then bias the fit). Its mean (u, v) is the keypoint in heat-map pixels
// (pixel centres at integers); the lobe's share of the normalised mass is its confidence. Unlike the
// lobe's centroid, the fit is not pulled inward where the map's border cuts the Gaussian off.
//
// Multi-lobe maps (FitHeatmapPeaks): when two maps put their strongest lobes at the same place
// (means closer than claim_distance_px, e.g. two adjacent fingertips), the map whose lobe is
// weaker yields it: it takes its strongest lobe that no stronger map has claimed, if that lobe holds
// at least min_alternative_confidence of its mass; otherwise it keeps the shared lobe. Maps are
// served in order of confidence, so the result does not depend on the keypoint order except for
// exact ties (broken by index).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace handpose {

struct HeatmapPeakOptions {
  // Values below threshold x (the map's maximum) are clamped to zero before normalising; in [0, 1).
  double relative_threshold = 0.2;
  // ... and values below this absolute floor as well (network outputs slightly below 0 are noise).
  double absolute_threshold = 0;
  // Pixels around the lobe's bounding box that also take part in the fit, as zeros (0: the lobe only).
  int fit_margin_px = 0;
  // Levenberg-Marquardt iterations at most.
  int max_iterations = 50;
  // Two maps claim the same lobe when their means are closer than this, heat-map pixels.
  double claim_distance_px = 1.5;
  // A map yields a shared lobe only for one of its own holding at least this share of its mass.
  double min_alternative_confidence = 0.1;

  void Check() const;
};

struct HeatmapPeak {
  // False when the map has nothing above the threshold (uv is then the map's centre, confidence 0).
  bool valid = false;
  // The fitted mean, heat-map pixels (x right, y down, pixel centres at integers).
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  // The fitted deviations and amplitude (of the normalised map), and the lobe's share of the
  // normalised mass, in (0, 1]: the keypoint's confidence.
  Eigen::Vector2d sigma = Eigen::Vector2d::Ones();
  double amplitude = 0;
  double confidence = 0;
  // Pixels in the lobe, and lobes in the map after thresholding.
  int lobe_pixels = 0;
  int lobes = 0;
  // Whether Levenberg-Marquardt converged inside the fit window (else uv is the lobe's centroid).
  bool fit_converged = false;
};

// One size x size map (row-major); the strongest lobe.
HeatmapPeak FitHeatmapPeak(std::span<const float> map, int size, const HeatmapPeakOptions& options = {});

// count maps of size x size, map after map; one peak a map, with shared lobes resolved as above.
std::vector<HeatmapPeak> FitHeatmapPeaks(std::span<const float> maps, int count, int size,
                                         const HeatmapPeakOptions& options = {});

}  // namespace handpose
