// Fits the 42 coefficients of one frame (paper section 4): PrPSO from a start pose (the previous
// frame's result in a sequence), the whole swarm scored in one tiled render pass a generation, then
// Nelder-Mead from the swarm's best to polish. A first, shorter swarm over the hand's global pose
// alone (position, orientation, wrist) catches up with fast motion before the fingers are searched. The search box is the coefficients' own bounds for
// the angles and a box around the start for position and orientation. The search radii (which also
// scale the simplex) are smaller than the paper's published code's (25 mm, 0.4 rad, 0.4 x each
// angle's range): starting from the previous frame, a swarm scattered that widely over 42 dimensions
// spends most of its 64 particles on poses far from the hand; on a rendered test frame, 50 generations
// reach a 4.2 mean objective with these radii and 11.6 with the code's (docs/results.md,
// "Model fitting").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "handpose/fit/fit_objective.h"
#include "handpose/optim/box_bounds.h"
#include "handpose/optim/nelder_mead.h"
#include "handpose/optim/particle_swarm.h"

namespace handpose {

struct FitFrameOptions {
  // PrPSO; swarm_size, max_generations and seed are taken from here (search_radius is set below).
  ParticleSwarmOptions swarm;
  // Nelder-Mead after the swarm; max_evaluations 0 skips it.
  NelderMeadOptions simplex;
  // Search radii: position (mm), orientation (rad), and the other angles as a fraction of their range.
  double position_radius_mm = 15;
  double orientation_radius = 0.2;
  double angle_radius_fraction = 0.1;
  // The box around the start: position +- (mm), orientation +- (rad, per rotation-vector component).
  double position_box_mm = 150;
  double orientation_box = 1.2;
  // The simplex's initial edges as a fraction of the search radii.
  double simplex_step_fraction = 0.1;
  // Coarse to fine: first this many generations over the hand's global pose only (position,
  // orientation, wrist: the 8 coefficients that move the whole hand), the fingers held, with the
  // global radii scaled by global_radius_scale; then the full swarm from there. 0: one stage.
  int global_generations = 40;
  double global_radius_scale = 2.0;
  // Finger restarts: after the polish, the thumb and each finger in turn get a small swarm of their
  // own over their coefficients alone (the rest held), with radii of finger_radius_fraction of each
  // angle's range — wide enough to leave a wrong basin (a finger bent the wrong way or lying on its
  // neighbour's place) that the full swarm's small radii do not reach; a finger's result is kept
  // where it lowers F, and a short polish follows any change. 0 generations: none (a sequence fit,
  // SequenceFrameOptions, runs 5 where the hand is seen).
  int finger_generations = 0;
  int finger_swarm_size = 32;
  double finger_radius_fraction = 0.4;
  // Restart neighbouring fingers together (the thumb alone, then little + ring, ring + middle,
  // middle + index) instead of each finger alone: a finger lying in its neighbour's place can only
  // leave it if the neighbour moves too.
  bool finger_pairs = false;
  // Best first: every group is restarted from the same pose and only the one that lowers F most is
  // kept; the other groups whose restart also lowered F are then restarted again from the new pose,
  // until none lowers it. In the fixed order (thumb, little, ..., index) a finger restarted before
  // the lost one can take the lost finger's place in the depth, which lowers F too and leaves both
  // wrong; the lost finger's own restart usually lowers F more.
  bool finger_best_first = false;
  // Curl candidates: after the global swarm, each finger (not the thumb) is tried in a few
  // anatomical configurations (straight, half curled, curled, a fist's, and its own with the middle
  // and end knuckles not bent backwards), its spread as it was or none, the rest of the hand held;
  // the configurations that lower F are taken before the full swarm starts. A finger curling behind
  // the others is otherwise often explained by one bent backwards to the bounds (both shorten it
  // in the depth), a basin the swarm's small radii never leave. Costs 37 poses a frame.
  bool curl_candidates = false;
  // Curl refits: after the polish, the best curl candidate of the fitted pose, if its F is within
  // curl_refit_margin (a fraction) of the fit's, gets a swarm of curl_refit_generations generations
  // (the full swarm's size and radii) and a quarter-budget polish of its own, and replaces the fit
  // only if it ends lower: a second hypothesis compared with the first after both are refined.
  // 0 generations: none.
  int curl_refit_generations = 0;
  double curl_refit_margin = 0.15;

  FitFrameOptions();
  void Check() const;
};

struct FitFrameResult {
  PoseCoefficients pose = PoseCoefficients::Zero();
  FitObjectiveTerms terms;           // F at pose
  double swarm_value = 0;            // F after the swarm, before Nelder-Mead
  int generations = 0;               // all swarm stages
  int fingers_moved = 0;             // fingers whose restart lowered F
  int fingers_recurled = 0;          // fingers whose curl candidate was taken
  std::int64_t evaluations = 0;      // poses scored (swarms + simplex)
  double seconds = 0;
};

// The coefficients of the thumb, then of each finger (little to index), or with pairs of each two
// neighbouring fingers: the groups of the finger restarts.
std::vector<std::vector<int>> FingerCoefficientGroups(bool pairs = false);

// The search box and radii around a start pose.
BoxBounds FitSearchBounds(const PoseCoefficients& start, const FitFrameOptions& options);
Eigen::VectorXd FitSearchRadii(const FitFrameOptions& options);

// objective must hold the frame (FitObjective::SetFrame). other_guesses (fewer than half the swarm;
// in a sequence the previous pose moved on at its last velocity) each seed particles: in the global swarm their
// global pose with the start's fingers; in the full swarm the guess itself, and the global swarm's
// result with the guess's fingers. The swarms stay centred on start, so a wrong guess costs a
// particle or two and compounds nothing.
FitFrameResult FitFrame(FitObjective& objective, const PoseCoefficients& start, const FitFrameOptions& options,
                        std::span<const PoseCoefficients> other_guesses = {});

}  // namespace handpose
