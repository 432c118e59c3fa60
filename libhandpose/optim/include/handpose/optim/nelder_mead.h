// Nelder-Mead simplex minimisation over a box, fortified so that it does not stall.
//
// The paper polishes the PrPSO result of its model fitting with a robust Nelder-Mead (Tseng 1995,
// "Fortified-descent simplicial search method", published in SIAM J. Optim. in 1999). The plain method can stall on a
// non-stationary point when its simplex flattens (McKinnon 1998); Tseng's remedy is to accept a step
// only if it decreases the worst value sufficiently, and otherwise to shrink, while keeping the simplex
// well shaped. What is implemented here follows that idea; it is not a transcription of Tseng's method:
//
// The initial simplex is right-angled: x_0 = start (projected) and x_0 + h_i e_i, or x_0 - h_i e_i
// where the former leaves the box. Coordinates are scaled by these initial steps h, so that
// millimetres and radians weigh alike in the simplex geometry: z = (x - x_best) / h. Each iteration, with the vertices sorted
// f_0 <= ... <= f_n, diameter D = max_i |z_i - z_0| (Euclidean) and centroid c of x_0..x_{n-1}:
//   1. reflect x_r = c + a (c - x_n); if f_r < f_0 try the expansion x_e = c + a g (c - x_n) and keep
//      the better of the two; else if f_r < f_{n-1} keep x_r; else if f_r < f_n try the outside
//      contraction x_oc = c + a b (c - x_n) (kept if f_oc <= f_r); else the inside contraction
//      x_ic = c - b (c - x_n) (kept if f_ic < f_n). (a, g, b, s = reflection, expansion, contraction,
//      shrink: 1, 2, 0.5, 0.5; with `adaptive`, Gao & Han 2012: 1, 1 + 2/n, 0.75 - 1/(2n), 1 - 1/n.)
//   2. sufficient descent (the fortification): a kept point y replaces x_n only if also
//      f_y <= f_n - sufficient_decrease * D^2; otherwise, and when step 1 keeps nothing, the simplex
//      shrinks towards the best vertex, x_i <- x_0 + s (x_i - x_0), and the n new vertices are scored
//      in one batch.
//   3. shape safeguard, every shape_check_interval iterations (default n; the check is an O(n^3)
//      determinant): when the normalised volume |det(z_1 - z_0, ..., z_n - z_0)|^(1/n) / D falls
//      under min_volume (1 for a fresh right-angled simplex, towards 0 as the simplex flattens), the
//      simplex is rebuilt right-angled around the best vertex, x_0 + D h_i e_i (pointing inwards where
//      that would leave the box), and its n new vertices scored in one batch (a restart). The check is
//      skipped in the iteration after a restart, whose shape narrow bounds may dictate.
// Every trial point is projected into the bounds (clipped, or wrapped for whole-turn angular
// coordinates, BoxBounds::Project); differences of angular coordinates go the short way round. A
// simplex pressed flat against a bound is caught by the shape safeguard.
//
// The run stops when the simplex has converged (f_n - f_0 <= f_tolerance and every vertex is within
// x_tolerance of the best in every coordinate), when the best value reaches target_value, or when
// max_evaluations is reached (checked before each iteration, whose trial points, shrink and restart
// batch may overshoot it by at most 2n + 2 evaluations, 2n + 4 with speculative_trials).
//
// Two entry points: MinimizeNelderMead scores one point a call; MinimizeNelderMeadBatch scores the n+1
// initial vertices, every shrink and every restart in one batch call (the renderer scores many poses a
// pass) and the trial points as batches of one column, or with speculative_trials all four trial
// points of an iteration as one batch. Both are deterministic (no random draws) and allocate nothing
// in their iteration loop, apart from what the objective does.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "handpose/optim/box_bounds.h"
#include "handpose/optim/objective.h"

namespace handpose {

struct NelderMeadOptions {
  // Edge of the initial right-angled simplex in every coordinate (> 0), unless initial_steps is set.
  double initial_step = 0.1;
  // Per-coordinate edges (> 0); overrides initial_step when not empty. Also the coordinate scale of
  // the simplex geometry (diameter, volume).
  Eigen::VectorXd initial_steps;
  // Budget of points scored (>= dimension + 1).
  std::int64_t max_evaluations = 20000;
  // Convergence: every vertex within x_tolerance of the best in every coordinate (>= 0) ...
  double x_tolerance = 1e-8;
  // ... and f_worst - f_best <= f_tolerance (>= 0).
  double f_tolerance = 1e-10;
  // Stop as soon as the best value is <= this (-infinity: never).
  double target_value = -std::numeric_limits<double>::infinity();
  // Gao & Han's dimension-dependent coefficients instead of the four below (better from ~10 dimensions).
  bool adaptive = false;
  double reflection = 1.0;   // > 0
  double expansion = 2.0;    // > 1 (x_e - c = reflection * expansion * (c - x_n))
  double contraction = 0.5;  // in (0, 1)
  double shrink = 0.5;       // in (0, 1)
  // Sufficient-descent factor of step 2 (>= 0; 0 gives the classical acceptance rules).
  double sufficient_decrease = 1e-4;
  // Normalised volume under which the simplex is rebuilt (in [0, 1); 0 never rebuilds).
  double min_volume = 1e-4;
  // Iterations between two checks of the volume (>= 0; 0 = the dimension, which keeps the O(n^3)
  // check at about the cost of the O(n^2) iterations between two checks).
  int shape_check_interval = 0;
  // Score the four trial points of an iteration (reflection, expansion, both contractions) in one
  // batch of four instead of one or two single points: the same steps, so the same result, at up to 4
  // evaluations but one batch call an iteration (for a renderer, one pass instead of two).
  bool speculative_trials = false;

  // Throws handpose::Error on a bad value.
  void Check() const;
};

enum class NelderMeadStop {
  kConverged,       // simplex within x_tolerance and f_tolerance
  kMaxEvaluations,  // max_evaluations reached
  kTargetValue,     // best value <= target_value
};

struct NelderMeadResult {
  Eigen::VectorXd x;  // the best vertex (inside the bounds)
  double value = std::numeric_limits<double>::infinity();
  std::int64_t evaluations = 0;  // points scored
  int iterations = 0;            // simplex steps (reflections tried)
  int expansions = 0;            // kept expansions
  int contractions = 0;          // kept contractions (outside or inside)
  int shrinks = 0;               // shrink steps
  int restarts = 0;              // simplices rebuilt by the shape safeguard
  NelderMeadStop stop = NelderMeadStop::kMaxEvaluations;
};

// One point a call.
NelderMeadResult MinimizeNelderMead(const Objective& objective, const BoxBounds& bounds, const Eigen::VectorXd& start,
                                    const NelderMeadOptions& options = {});

// Initial simplex, shrinks and restarts scored in one batch call each.
NelderMeadResult MinimizeNelderMeadBatch(const BatchObjective& objective, const BoxBounds& bounds,
                                         const Eigen::VectorXd& start, const NelderMeadOptions& options = {});

const char* ToString(NelderMeadStop stop);

}  // namespace handpose
