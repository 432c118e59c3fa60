#include "handpose/fit/fit_frame.h"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/model/pose_coefficients.h"

namespace handpose {

namespace {

// A swarm over one finger group's coefficients alone, from `from` (finger restarts); `attempt`
// varies the seed between rounds of the best-first order.
ParticleSwarmResult RestartFingerGroup(const BatchObjective& batch, const BoxBounds& bounds, const Eigen::VectorXd& from,
                                       const std::vector<int>& group, std::uint64_t attempt, const FitFrameOptions& options) {
  ParticleSwarmOptions finger = options.swarm;
  finger.swarm_size = options.finger_swarm_size;
  finger.max_generations = options.finger_generations;
  finger.seed = options.swarm.seed ^ (0x5bd1e995ull + attempt);
  finger.search_radius = Eigen::VectorXd::Zero(kPoseCoefficientCount);
  for (int i : group) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    finger.search_radius[i] = options.finger_radius_fraction * (info.upper - info.lower);
  }
  return MinimizeParticleSwarm(batch, bounds, from, finger);
}

// A quarter of the simplex budget from x (of F value), after a restart moved part of the pose;
// x and value take the polished pose where it is lower.
void PolishBriefly(const BatchObjective& batch, const BoxBounds& bounds, const Eigen::VectorXd& radii,
                   const FitFrameOptions& options, Eigen::VectorXd& x, double& value) {
  if (options.simplex.max_evaluations <= 0) return;
  NelderMeadOptions simplex = options.simplex;
  // Nelder-Mead needs a simplex's evaluations at least.
  simplex.max_evaluations = std::max<std::int64_t>(kPoseCoefficientCount + 1, options.simplex.max_evaluations / 4);
  simplex.initial_steps = options.simplex_step_fraction * radii;
  const NelderMeadResult polished = MinimizeNelderMeadBatch(batch, bounds, x, simplex);
  if (polished.value < value) {
    x = polished.x;
    value = polished.value;
  }
}

// The finger restarts after the polish (FitFrameOptions::finger_generations): moves best (of F
// best_value) where a restart lowers F, then polishes once more.
void RestartFingers(const BatchObjective& batch, const BoxBounds& bounds, const Eigen::VectorXd& radii,
                    const FitFrameOptions& options, double best_value, Eigen::VectorXd& best, FitFrameResult& result) {
  const std::vector<std::vector<int>> groups = FingerCoefficientGroups(options.finger_pairs);
  if (!options.finger_best_first) {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const ParticleSwarmResult restarted = RestartFingerGroup(batch, bounds, best, groups[g], g, options);
      result.generations += restarted.generations;
      if (restarted.value < best_value) {
        best = restarted.x;
        best_value = restarted.value;
        ++result.fingers_moved;
      }
    }
  } else {
    std::vector<std::size_t> candidates(groups.size());
    for (std::size_t g = 0; g < groups.size(); ++g) candidates[g] = g;
    for (std::uint64_t round = 0; !candidates.empty(); ++round) {
      std::vector<std::size_t> improved;
      double round_value = best_value;
      Eigen::VectorXd round_best;
      std::size_t round_group = groups.size();
      for (std::size_t g : candidates) {
        const ParticleSwarmResult restarted =
            RestartFingerGroup(batch, bounds, best, groups[g], g + groups.size() * round, options);
        result.generations += restarted.generations;
        if (restarted.value >= best_value) continue;
        improved.push_back(g);
        if (restarted.value < round_value) {
          round_value = restarted.value;
          round_best = restarted.x;
          round_group = g;
        }
      }
      if (round_group == groups.size()) break;
      best = round_best;
      best_value = round_value;
      ++result.fingers_moved;
      candidates.clear();
      for (std::size_t g : improved) {
        if (g != round_group) candidates.push_back(g);
      }
    }
  }
  if (result.fingers_moved > 0) PolishBriefly(batch, bounds, radii, options, best, best_value);
}

// Finger configurations of the curl candidates (flexion at the base, middle and end knuckles, rad).
struct FingerCurl {
  double base, middle, end;
};
constexpr FingerCurl kFingerCurls[] = {{0.0, 0.0, 0.0}, {-0.6, -0.6, -0.4}, {-1.1, -1.0, -0.7}, {-1.4, -1.3, -1.1}};

// The best of the curl candidates from `from` (of F from_value): each finger tried at kFingerCurls
// (its spread kept or zeroed) and with its knuckles unbent, the rest held; the fingers whose best
// candidate lowers F are also tried all together. Returns the lowest candidate (pose, F, fingers
// changed), which the caller takes or refines.
struct CurlCandidate {
  Eigen::VectorXd pose;
  double value = 0;
  int fingers = 0;
};

CurlCandidate BestFingerCurls(const BatchObjective& batch, const BoxBounds& bounds, const Eigen::VectorXd& from,
                              double from_value) {
  constexpr int kCurls = static_cast<int>(std::size(kFingerCurls));
  constexpr int kPerFinger = 2 * kCurls + 1;  // each curl with the spread kept or zeroed, and the unbent own
  Eigen::MatrixXd candidates(kPoseCoefficientCount, coeff::kFingerCount * kPerFinger);
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    for (int c = 0; c < kPerFinger; ++c) {
      Eigen::VectorXd pose = from;
      if (c < 2 * kCurls) {
        const FingerCurl& curl = kFingerCurls[c / 2];
        pose[coeff::FingerPhi(f)] = curl.base;
        pose[coeff::FingerKnuckleMid(f)] = curl.middle;
        pose[coeff::FingerKnuckleEnd(f)] = curl.end;
        if (c % 2 == 1) pose[coeff::FingerTheta(f)] = 0;
      } else {
        pose[coeff::FingerKnuckleMid(f)] = std::min(0.0, pose[coeff::FingerKnuckleMid(f)]);
        pose[coeff::FingerKnuckleEnd(f)] = std::min(0.0, pose[coeff::FingerKnuckleEnd(f)]);
      }
      candidates.col(f * kPerFinger + c) = pose.cwiseMax(bounds.lower).cwiseMin(bounds.upper);
    }
  }
  Eigen::VectorXd values;
  batch(candidates, values);
  CurlCandidate best;
  Eigen::Index best_index = 0;
  best.value = values.minCoeff(&best_index);
  best.pose = candidates.col(best_index);
  best.fingers = 1;
  Eigen::VectorXd combined = from;
  int winners = 0;
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    Eigen::Index finger_best = -1;
    if (values.segment(f * kPerFinger, kPerFinger).minCoeff(&finger_best) >= from_value) continue;
    finger_best += f * kPerFinger;
    for (int i : {coeff::FingerTheta(f), coeff::FingerPhi(f), coeff::FingerKnuckleMid(f), coeff::FingerKnuckleEnd(f)}) {
      combined[i] = candidates(i, finger_best);
    }
    ++winners;
  }
  if (winners >= 2) {
    Eigen::VectorXd combined_value;
    batch(combined, combined_value);
    if (combined_value[0] < best.value) best = {combined, combined_value[0], winners};
  }
  return best;
}

}  // namespace

FitFrameOptions::FitFrameOptions() {
  swarm.swarm_size = 64;
  swarm.max_generations = 80;
  simplex.max_evaluations = 800;
  simplex.adaptive = true;
  simplex.speculative_trials = true;
  simplex.x_tolerance = 1e-4;
  simplex.f_tolerance = 1e-4;
}

void FitFrameOptions::Check() const {
  swarm.Check();
  if (simplex.max_evaluations > 0) simplex.Check();
  CheckInput(position_radius_mm > 0 && orientation_radius > 0 && angle_radius_fraction > 0, "FitFrameOptions",
             "search radii must be positive");
  CheckInput(position_box_mm > 0 && orientation_box > 0, "FitFrameOptions", "the search box must be positive");
  CheckInput(simplex_step_fraction > 0, "FitFrameOptions", "simplex_step_fraction must be positive");
  CheckInput(global_generations >= 0 && global_radius_scale > 0, "FitFrameOptions",
             "global_generations must be >= 0 and global_radius_scale positive");
  CheckInput(curl_refit_generations >= 0 && curl_refit_margin >= 0, "FitFrameOptions",
             "curl_refit_generations and curl_refit_margin must be >= 0");
  CheckInput(finger_generations >= 0 && finger_swarm_size >= 2 && finger_radius_fraction > 0, "FitFrameOptions",
             "finger_generations must be >= 0, finger_swarm_size >= 2 and finger_radius_fraction positive");
}

std::vector<std::vector<int>> FingerCoefficientGroups(bool pairs) {
  std::vector<std::vector<int>> fingers;
  for (int f = 0; f < coeff::kFingerCount; ++f) {
    fingers.push_back({coeff::FingerRootTheta(f), coeff::FingerRootPhi(f), coeff::FingerTheta(f), coeff::FingerPhi(f),
                       coeff::FingerKnuckleMid(f), coeff::FingerKnuckleEnd(f), coeff::FingerTwist(f)});
  }
  std::vector<std::vector<int>> groups;
  groups.push_back({coeff::kThumbTheta, coeff::kThumbPhi, coeff::kThumbK1Theta, coeff::kThumbK1Phi, coeff::kThumbK2Phi,
                    coeff::kThumbTwist});
  if (!pairs) {
    groups.insert(groups.end(), fingers.begin(), fingers.end());
    return groups;
  }
  for (int f = 0; f + 1 < coeff::kFingerCount; ++f) {
    std::vector<int> pair = fingers[static_cast<std::size_t>(f)];
    pair.insert(pair.end(), fingers[static_cast<std::size_t>(f + 1)].begin(), fingers[static_cast<std::size_t>(f + 1)].end());
    groups.push_back(pair);
  }
  return groups;
}

Eigen::VectorXd FitSearchRadii(const FitFrameOptions& options) {
  Eigen::VectorXd radii(kPoseCoefficientCount);
  for (int i = 0; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    if (i <= coeff::kPositionZ) {
      radii[i] = options.position_radius_mm;
    } else if (i <= coeff::kOrientationZ) {
      radii[i] = options.orientation_radius;
    } else {
      radii[i] = options.angle_radius_fraction * (info.upper - info.lower);
    }
  }
  return radii;
}

BoxBounds FitSearchBounds(const PoseCoefficients& start, const FitFrameOptions& options) {
  BoxBounds bounds;
  bounds.lower.resize(kPoseCoefficientCount);
  bounds.upper.resize(kPoseCoefficientCount);
  for (int i = 0; i < kPoseCoefficientCount; ++i) {
    const CoefficientInfo& info = PoseCoefficientTable()[static_cast<std::size_t>(i)];
    if (i <= coeff::kPositionZ) {
      bounds.lower[i] = start[i] - options.position_box_mm;
      bounds.upper[i] = start[i] + options.position_box_mm;
    } else if (i <= coeff::kOrientationZ) {
      bounds.lower[i] = start[i] - options.orientation_box;
      bounds.upper[i] = start[i] + options.orientation_box;
    } else {
      // The angle's bounds, widened to hold a start that lies outside them.
      bounds.lower[i] = std::min(info.lower, start[i]);
      bounds.upper[i] = std::max(info.upper, start[i]);
    }
  }
  return bounds;
}

FitFrameResult FitFrame(FitObjective& objective, const PoseCoefficients& start, const FitFrameOptions& options,
                        std::span<const PoseCoefficients> other_guesses) {
  options.Check();
  CheckPoseCoefficients(start, "fit: start pose");
  CheckInput(2 * other_guesses.size() < static_cast<std::size_t>(options.swarm.swarm_size), "fit",
             "each guess of the pose takes two particles: give fewer guesses than half the swarm");
  for (const PoseCoefficients& guess : other_guesses) CheckPoseCoefficients(guess, "fit: a guess of the pose");
  const auto guesses = static_cast<Eigen::Index>(other_guesses.size());
  constexpr int kGlobal = coeff::kWristPhi + 1;  // position, orientation, wrist
  const auto began = std::chrono::steady_clock::now();
  const std::int64_t evaluations_before = objective.evaluations();
  const BoxBounds bounds = FitSearchBounds(start, options);
  const Eigen::VectorXd radii = FitSearchRadii(options);
  const BatchObjective batch = [&objective](const Eigen::MatrixXd& particles, Eigen::VectorXd& values) {
    objective.Evaluate(particles, values);
  };

  FitFrameResult result;
  Eigen::VectorXd swarm_start = start;
  if (options.global_generations > 0) {
    ParticleSwarmOptions global = options.swarm;
    global.max_generations = options.global_generations;
    global.seed = options.swarm.seed ^ 0x9e3779b9ull;
    global.search_radius = Eigen::VectorXd::Zero(kPoseCoefficientCount);
    global.search_radius.head<coeff::kWristPhi + 1>() = options.global_radius_scale * radii.head<coeff::kWristPhi + 1>();
    Eigen::MatrixXd global_guesses(kPoseCoefficientCount, guesses);
    for (Eigen::Index g = 0; g < guesses; ++g) {
      global_guesses.col(g) = start;
      global_guesses.col(g).head<kGlobal>() = other_guesses[static_cast<std::size_t>(g)].head<kGlobal>();
    }
    const ParticleSwarmResult global_result = MinimizeParticleSwarm(batch, bounds, start, global_guesses, global);
    swarm_start = global_result.x;
    result.generations += global_result.generations;
    if (options.curl_candidates) {
      const CurlCandidate curl = BestFingerCurls(batch, bounds, swarm_start, global_result.value);
      if (curl.value < global_result.value) {
        swarm_start = curl.pose;
        result.fingers_recurled = curl.fingers;
      }
    }
  } else if (options.curl_candidates) {
    const double start_value = objective.EvaluateTerms(start).total;
    const CurlCandidate curl = BestFingerCurls(batch, bounds, swarm_start, start_value);
    if (curl.value < start_value) {
      swarm_start = curl.pose;
      result.fingers_recurled = curl.fingers;
    }
  }
  ParticleSwarmOptions swarm = options.swarm;
  swarm.search_radius = radii;
  Eigen::MatrixXd full_guesses(kPoseCoefficientCount, 2 * guesses);
  for (Eigen::Index g = 0; g < guesses; ++g) {
    full_guesses.col(2 * g) = other_guesses[static_cast<std::size_t>(g)];
    full_guesses.col(2 * g + 1) = other_guesses[static_cast<std::size_t>(g)];
    full_guesses.col(2 * g + 1).head<kGlobal>() = swarm_start.head<kGlobal>();
  }
  const ParticleSwarmResult swarm_result = MinimizeParticleSwarm(batch, bounds, swarm_start, full_guesses, swarm);
  result.generations += swarm_result.generations;
  result.swarm_value = swarm_result.value;
  Eigen::VectorXd best = swarm_result.x;
  double best_value = swarm_result.value;
  if (options.simplex.max_evaluations > 0) {
    NelderMeadOptions simplex = options.simplex;
    simplex.initial_steps = options.simplex_step_fraction * radii;
    const NelderMeadResult polished = MinimizeNelderMeadBatch(batch, bounds, best, simplex);
    if (polished.value < swarm_result.value) {
      best = polished.x;
      best_value = polished.value;
    }
  }
  if (options.curl_refit_generations > 0) {
    // A second hypothesis: the best curl candidate of the fitted pose, refined by a short swarm and
    // polish of its own, replaces the fit only if it ends lower. Both are compared refined, so a
    // candidate is not taken for lowering F against a start that refining would have lowered more.
    const CurlCandidate curl = BestFingerCurls(batch, bounds, best, best_value);
    if (curl.value < best_value * (1 + options.curl_refit_margin)) {
      ParticleSwarmOptions refit = swarm;
      refit.max_generations = options.curl_refit_generations;
      refit.seed = options.swarm.seed ^ 0x7f4a7c15ull;
      const ParticleSwarmResult refit_result = MinimizeParticleSwarm(batch, bounds, curl.pose, refit);
      result.generations += refit_result.generations;
      Eigen::VectorXd candidate = refit_result.x;
      double candidate_value = refit_result.value;
      PolishBriefly(batch, bounds, radii, options, candidate, candidate_value);
      if (candidate_value < best_value) {
        best = candidate;
        best_value = candidate_value;
        result.fingers_recurled = curl.fingers;
      }
    }
  }
  if (options.finger_generations > 0) {
    RestartFingers(batch, bounds, radii, options, best_value, best, result);
  }
  result.pose = best;
  result.terms = objective.EvaluateTerms(result.pose);
  result.evaluations = objective.evaluations() - evaluations_before;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  return result;
}

}  // namespace handpose
