// The poses.jsonl record (pose_record.h) of one solved frame: the coefficients and scale, the 14 NYU
// evaluation keypoints posed and projected (uvd and xyz), their confidences from the targets, and the
// residuals of the fit (mean image distance to all targets, mean 3D distance to the 3D ones; both
// weighted by the targets' confidences, as the IK weighs them, so that a target the tracker trusts
// little does not make a good fit look bad to its coasting and restart checks).
#pragma once

#include <vector>

#include "handpose/ik/ik_objective.h"
#include "handpose/ik/ik_solver.h"
#include "handpose/ik/pose_record.h"

namespace handpose {

// The model keypoints of the 14 NYU evaluation joints, in the label order. Throws Error naming one the
// model lacks.
std::vector<int> NyuEvaluationKeypoints(const HandModel& model);

// record.timings_ms gets "swarm" and "lm" from the result; callers add their own stages. targets may be
// any subset of keypoints; a record keypoint without a target gets confidence 0.
PoseRecord MakePoseRecord(const IkObjective& objective, int frame, const IkResult& result,
                          const std::vector<IkTarget>& targets);

}  // namespace handpose
