#include "handpose/model/nyu_keypoint_targets.h"

#include "handpose/core/error.h"
#include "handpose/core/nyu_joints.h"

namespace handpose {

std::vector<KeypointTarget> NyuEvaluationTargets(const HandModel& model, const JointFrame& uvd,
                                                 const CameraIntrinsics& camera) {
  CheckInput(uvd.rows() == kNyuEvaluationJointCount, "NYU targets",
             "a frame must hold the 14 evaluation joints, it holds " + std::to_string(uvd.rows()));
  const std::vector<std::string> names = NyuEvaluationJointNames();
  std::vector<KeypointTarget> targets;
  for (int i = 0; i < kNyuEvaluationJointCount; ++i) {
    const std::string& name = names[static_cast<std::size_t>(i)];
    const int keypoint = model.FindKeypoint(name);
    CheckInput(keypoint >= 0, "NYU targets", "the model has no keypoint " + name);
    CheckInput(uvd(i, 2) > 0, "NYU targets", "joint " + name + " has no depth");
    targets.push_back({keypoint, UvdToXyz(camera, uvd.row(i).transpose())});
  }
  return targets;
}

}  // namespace handpose
