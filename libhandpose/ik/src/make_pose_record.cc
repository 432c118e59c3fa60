#include "handpose/ik/make_pose_record.h"

#include <cmath>

#include "handpose/core/error.h"
#include "handpose/core/nyu_joints.h"

namespace handpose {

std::vector<int> NyuEvaluationKeypoints(const HandModel& model) {
  std::vector<int> keypoints;
  for (const std::string& name : NyuEvaluationJointNames()) {
    const int k = model.FindKeypoint(name);
    CheckInput(k >= 0, "NyuEvaluationKeypoints", "the model has no keypoint " + name);
    keypoints.push_back(k);
  }
  return keypoints;
}

PoseRecord MakePoseRecord(const IkObjective& objective, int frame, const IkResult& result,
                          const std::vector<IkTarget>& targets) {
  const HandModel& model = objective.model();
  const CameraIntrinsics& camera = objective.camera();
  const std::vector<Eigen::Vector3d> positions = model.KeypointPositions(result.coefficients, result.scale);
  PoseRecord record;
  record.frame = frame;
  record.side = model.side();
  record.coefficients = result.coefficients;
  record.scale = result.scale;
  record.objective = result.value;
  const std::vector<std::string> names = NyuEvaluationJointNames();
  const std::vector<int> keypoints = NyuEvaluationKeypoints(model);
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    PoseRecordKeypoint keypoint;
    keypoint.name = names[i];
    keypoint.xyz = positions[static_cast<std::size_t>(keypoints[i])];
    keypoint.uvd = XyzToUvd(camera, keypoint.xyz);
    keypoint.confidence = 0;
    for (const IkTarget& target : targets) {
      if (target.keypoint == keypoints[i]) keypoint.confidence = target.confidence;
    }
    record.keypoints.push_back(keypoint);
  }
  double sum_px = 0, sum_mm = 0, count_px = 0, count_mm = 0;
  for (const IkTarget& target : targets) {
    const double w = target.confidence;  // as the IK weighs it
    const Eigen::Vector3d& p = positions[static_cast<std::size_t>(target.keypoint)];
    const Eigen::Vector3d uvd = XyzToUvd(camera, p);
    sum_px += w * (uvd.head<2>() - target.uvd.head<2>()).norm();
    count_px += w;
    if (target.has_depth) {
      sum_mm += w * (p - UvdToXyz(camera, target.uvd)).norm();
      count_mm += w;
    }
  }
  record.residual_px = count_px > 0 ? sum_px / count_px : 0;
  if (count_mm > 0) record.residual_mm = sum_mm / count_mm;
  record.timings_ms = {{"swarm", result.swarm_ms}, {"lm", result.lm_ms}};
  return record;
}

}  // namespace handpose
