#include "handpose/model/scale_finger_lengths.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

void FingerLengths::Check() const {
  for (double f : factor) CheckInput(std::isfinite(f) && f >= 0.5 && f <= 2.0, "FingerLengths", "factors must lie in [0.5, 2]");
}

HandModel ScaleFingerLengths(const HandModel& model, const FingerLengths& lengths) {
  lengths.Check();
  std::vector<Joint> joints = model.mesh().skeleton.joints();
  std::vector<Keypoint> keypoints = model.keypoints();
  for (int finger = 0; finger <= coeff::kFingerCount; ++finger) {
    const double factor = lengths.factor[static_cast<std::size_t>(finger)];
    const std::string name = "finger" + std::to_string(finger == coeff::kFingerCount ? 5 : finger + 1);
    for (const char* phalanx : {"joint2", "joint3"}) {
      const int joint = model.mesh().skeleton.Require(name + phalanx, "ScaleFingerLengths");
      joints[static_cast<std::size_t>(joint)].rest_local.translation() *= factor;
      for (Keypoint& keypoint : keypoints) {
        if (keypoint.joint == joint) keypoint.local *= factor;
      }
    }
  }
  SkinnedMesh mesh = model.mesh();
  mesh.skeleton = Skeleton(std::move(joints));
  return HandModel(std::move(mesh), std::move(keypoints), model.source(), model.side());
}

}  // namespace handpose
