#include "handpose/eval/load_joint_file.h"

#include <algorithm>

#include "handpose/core/error.h"
#include "handpose/core/joints_text.h"
#include "handpose/core/mat_file.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"

namespace handpose {
namespace {

JointFrames SelectEvaluationJoints(const JointFrames& all_joints, const std::filesystem::path& path, bool keep_depth) {
  JointFrames selected;
  selected.reserve(all_joints.size());
  for (const JointFrame& frame : all_joints) {
    if (frame.rows() != kNyuJointCount) {
      ThrowFileError(path, "holds " + std::to_string(frame.rows()) + " joints a frame, expected NYU's 36");
    }
    JointFrame joints(kNyuEvaluationJointCount, 3);
    for (int i = 0; i < kNyuEvaluationJointCount; ++i) {
      joints.row(i) = frame.row(NyuEvaluationJointIndices()[static_cast<std::size_t>(i)]);
      if (!keep_depth) joints(i, 2) = 0;
    }
    selected.push_back(joints);
  }
  return selected;
}

}  // namespace

JointFile LoadJointFile(const std::filesystem::path& path, int camera) {
  JointFile file;
  file.name = path.stem().string();
  if (path.extension() != ".mat") {
    file.uvd = ReadJointsText(path, kNyuEvaluationJointCount);
    file.has_depth = true;
    return file;
  }
  const std::vector<std::string> variables = ListMatVariables(path);
  const auto has = [&](const char* name) { return std::find(variables.begin(), variables.end(), name) != variables.end(); };
  if (has("pred_joint_uvconf")) {
    file.uvd = SelectEvaluationJoints(ReadNyuPredictions(path).uvconf, path, false);
    file.has_depth = false;
  } else if (has("joint_uvd")) {
    const NyuJointData data = ReadNyuJointData(path);
    if (camera < 1 || camera > static_cast<int>(data.joint_uvd.size())) {
      ThrowFileError(path, "has " + std::to_string(data.joint_uvd.size()) + " cameras, camera " +
                               std::to_string(camera) + " was asked for");
    }
    file.uvd = SelectEvaluationJoints(data.joint_uvd[static_cast<std::size_t>(camera - 1)], path, true);
    file.has_depth = true;
  } else {
    ThrowFileError(path, "has neither 'pred_joint_uvconf' (NYU predictions) nor 'joint_uvd' (NYU joint data)");
  }
  return file;
}

}  // namespace handpose
