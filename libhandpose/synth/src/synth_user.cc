#include "handpose/synth/synth_user.h"

#include "handpose/core/error.h"

namespace handpose {

void UserShapeOptions::Check() const {
  CheckInput(min_scale > 0 && max_scale >= min_scale, "synth", "scales must be positive and ordered");
  CheckInput(finger_length_variation >= 0 && finger_length_variation < 0.5, "synth",
             "finger_length_variation must lie in [0, 0.5)");
  CheckInput(min_wrist_radius_mm > 0 && max_wrist_radius_mm >= min_wrist_radius_mm && min_forearm_radius_mm > 0 &&
                 max_forearm_radius_mm >= min_forearm_radius_mm,
             "synth", "arm radii must be positive and ordered");
  CheckInput(min_thickness_offset_mm > -10 && max_thickness_offset_mm < 10 && max_thickness_offset_mm >= min_thickness_offset_mm,
             "synth", "thickness offsets must be ordered and lie in (-10, 10) mm");
  CheckInput(sleeve_probability >= 0 && sleeve_probability <= 1, "synth", "sleeve_probability must lie in [0, 1]");
}

SynthUser DrawSynthUser(const UserShapeOptions& options, Rng& rng) {
  options.Check();
  SynthUser user;
  user.scale = rng.Uniform(options.min_scale, options.max_scale);
  for (double& factor : user.finger_lengths.factor) {
    factor = 1.0 + rng.Uniform(-options.finger_length_variation, options.finger_length_variation);
  }
  user.arm.wrist_radius_mm = user.scale * rng.Uniform(options.min_wrist_radius_mm, options.max_wrist_radius_mm);
  user.arm.forearm_radius_mm =
      std::max(user.arm.wrist_radius_mm, user.scale * rng.Uniform(options.min_forearm_radius_mm, options.max_forearm_radius_mm));
  user.arm.forearm_length_mm = user.scale * rng.Uniform(230, 290);
  // Both draws always happen, so the stream does not depend on the outcome.
  const double sleeve_draw = rng.Uniform();
  const double sleeve_start = rng.Uniform(60, 250);
  const double sleeve_extra = rng.Uniform(4, 12);
  if (sleeve_draw < options.sleeve_probability) {
    user.arm.sleeve_start_mm = sleeve_start;
    user.arm.sleeve_radius_mm = user.arm.forearm_radius_mm + sleeve_extra;
  }
  if (options.max_thickness_offset_mm > options.min_thickness_offset_mm) {
    user.thickness_offset_mm = rng.Uniform(options.min_thickness_offset_mm, options.max_thickness_offset_mm);
    user.arm.wrist_radius_mm += user.scale * user.thickness_offset_mm;
    user.arm.forearm_radius_mm += user.scale * user.thickness_offset_mm;
    user.arm.sleeve_radius_mm += user.scale * user.thickness_offset_mm;
  }
  return user;
}

nlohmann::json SynthUserToJson(const SynthUser& user) {
  nlohmann::json lengths = nlohmann::json::array();
  for (double factor : user.finger_lengths.factor) lengths.push_back(factor);
  return {{"scale", user.scale},
          {"finger_lengths", lengths},
          {"thickness_offset_mm", user.thickness_offset_mm},
          {"wrist_radius_mm", user.arm.wrist_radius_mm},
          {"forearm_radius_mm", user.arm.forearm_radius_mm},
          {"forearm_length_mm", user.arm.forearm_length_mm},
          {"sleeve_start_mm", user.arm.sleeve_start_mm},
          {"sleeve_radius_mm", user.arm.sleeve_radius_mm}};
}

}  // namespace handpose
