// The person a synthetic frame shows: hand size (a uniform scale of the model), finger lengths, and
// the arm behind the hand (a forearm that widens from the wrist, an upper arm, sometimes a sleeve).
// Varying these per user is what lets a forest or a ConvNet trained on synthetic data work on hands
// it has not seen; a dataset holds one user or several, each drawn from the dataset's seed.
#pragma once

#include <nlohmann/json.hpp>

#include "handpose/core/random.h"
#include "handpose/model/scale_finger_lengths.h"

namespace handpose {

struct ArmShape {
  double wrist_radius_mm = 27;    // forearm radius just behind the wrist
  double forearm_radius_mm = 34;  // radius at the thick part of the forearm, towards the elbow
  double forearm_length_mm = 260;
  // A sleeve from this distance behind the wrist to the shoulder (negative: bare arm), with this radius.
  double sleeve_start_mm = -1;
  double sleeve_radius_mm = 45;
};

struct SynthUser {
  double scale = 1;
  FingerLengths finger_lengths;
  // The hand's surface moved along its normals by this much (mm at scale 1; thicken_hand_mesh.h).
  double thickness_offset_mm = 0;
  ArmShape arm;
};

struct UserShapeOptions {
  // Hand scale of the model, uniform in [min_scale, max_scale].
  double min_scale = 0.85;
  double max_scale = 1.15;
  // Each finger's length factor, uniform in 1 +- finger_length_variation.
  double finger_length_variation = 0.08;
  // The hand's thickness offset (mm at scale 1), uniform in the range; the wrist and the forearm
  // thicken with it. Drawn only when the range is not empty, so datasets without it stay the same.
  double min_thickness_offset_mm = 0;
  double max_thickness_offset_mm = 0;
  // Forearm radii (mm at scale 1, scaled with the hand), uniform in their ranges.
  double min_wrist_radius_mm = 23;
  double max_wrist_radius_mm = 30;
  double min_forearm_radius_mm = 30;
  double max_forearm_radius_mm = 40;
  // Probability that a user wears a sleeve, which starts 60-250 mm behind the wrist
  // and is 4-12 mm thicker than the forearm.
  double sleeve_probability = 0.4;

  void Check() const;
};

SynthUser DrawSynthUser(const UserShapeOptions& options, Rng& rng);

nlohmann::json SynthUserToJson(const SynthUser& user);

}  // namespace handpose
