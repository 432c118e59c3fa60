#include "handpose/core/nyu_mat_files.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"
#include "handpose/core/mat_file.h"
#include "handpose/core/plausible_coordinate.h"

namespace handpose {
namespace {

std::string DimsText(const std::vector<std::size_t>& dims) {
  std::string text;
  for (std::size_t d : dims) text += (text.empty() ? "" : " x ") + std::to_string(d);
  return text;
}

// Splits a (groups x frames x joints x 3) array into [group][frame] matrices.
std::vector<JointFrames> SplitJointArray(const MatArray& array, const std::filesystem::path& path,
                                         const std::string& name) {
  std::vector<std::size_t> dims = array.dims;
  if (dims.size() == 3) dims.insert(dims.begin(), 1);  // a single camera saved without its leading 1
  if (dims.size() != 4 || dims[3] != 3) {
    ThrowFileError(path, "'" + name + "' is " + DimsText(array.dims) + ", expected cameras x frames x joints x 3");
  }
  if (dims[0] == 0 || dims[1] == 0 || dims[2] == 0) ThrowFileError(path, "'" + name + "' is empty");
  MatArray shaped{dims, {}};
  std::vector<JointFrames> groups(dims[0], JointFrames(dims[1], JointFrame(static_cast<Eigen::Index>(dims[2]), 3)));
  for (std::size_t g = 0; g < dims[0]; ++g) {
    for (std::size_t f = 0; f < dims[1]; ++f) {
      for (std::size_t j = 0; j < dims[2]; ++j) {
        for (std::size_t c = 0; c < 3; ++c) {
          const double value = array.data[shaped.Index({g, f, j, c})];
          if (!IsPlausibleCoordinate(value)) {
            ThrowFileError(path, "'" + name + "' has a non-finite or absurd value (beyond 1e6) at frame " + std::to_string(f + 1) +
                                     ", joint " + std::to_string(j + 1));
          }
          groups[g][f](static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(c)) = value;
        }
      }
    }
  }
  return groups;
}

MatArray JoinJointArray(const std::vector<JointFrames>& groups, const std::filesystem::path& path,
                        const std::string& name) {
  const std::size_t frames = groups.empty() ? 0 : groups[0].size();
  const std::size_t joints = frames == 0 ? 0 : static_cast<std::size_t>(groups[0][0].rows());
  MatArray array{{groups.size(), frames, joints, 3}, {}};
  array.data.assign(array.Count(), 0.0);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].size() != frames) ThrowFileError(path, "'" + name + "': cameras have different frame counts");
    for (std::size_t f = 0; f < frames; ++f) {
      if (static_cast<std::size_t>(groups[g][f].rows()) != joints) {
        ThrowFileError(path, "'" + name + "': frames have different joint counts");
      }
      for (std::size_t j = 0; j < joints; ++j) {
        for (std::size_t c = 0; c < 3; ++c) {
          array.data[array.Index({g, f, j, c})] = groups[g][f](static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(c));
        }
      }
    }
  }
  return array;
}

}  // namespace

NyuJointData ReadNyuJointData(const std::filesystem::path& path) {
  NyuJointData data;
  data.joint_uvd = SplitJointArray(ReadMatArray(path, "joint_uvd"), path, "joint_uvd");
  data.joint_xyz = SplitJointArray(ReadMatArray(path, "joint_xyz"), path, "joint_xyz");
  if (data.joint_uvd.size() != data.joint_xyz.size() || data.joint_uvd[0].size() != data.joint_xyz[0].size()) {
    ThrowFileError(path, "joint_uvd and joint_xyz differ in cameras or frames");
  }
  const std::vector<std::string> variables = ListMatVariables(path);
  if (std::find(variables.begin(), variables.end(), "joint_names") != variables.end()) {
    data.joint_names = ReadMatStrings(path, "joint_names");
  }
  return data;
}

void WriteNyuJointData(const std::filesystem::path& path, const NyuJointData& data) {
  std::vector<MatVariable> variables;
  if (!data.joint_names.empty()) variables.push_back({"joint_names", {}, data.joint_names});
  variables.push_back({"joint_uvd", JoinJointArray(data.joint_uvd, path, "joint_uvd"), {}});
  variables.push_back({"joint_xyz", JoinJointArray(data.joint_xyz, path, "joint_xyz"), {}});
  WriteMatFile(path, variables);
}

NyuPredictions ReadNyuPredictions(const std::filesystem::path& path) {
  NyuPredictions predictions;
  std::vector<JointFrames> groups = SplitJointArray(ReadMatArray(path, "pred_joint_uvconf"), path, "pred_joint_uvconf");
  if (groups.size() != 1) ThrowFileError(path, "'pred_joint_uvconf' must hold one camera");
  predictions.uvconf = std::move(groups[0]);
  const std::vector<std::string> variables = ListMatVariables(path);
  if (std::find(variables.begin(), variables.end(), "conv_joint_names") != variables.end()) {
    predictions.joint_names = ReadMatStrings(path, "conv_joint_names");
  }
  return predictions;
}

void WriteNyuPredictions(const std::filesystem::path& path, const NyuPredictions& predictions) {
  std::vector<MatVariable> variables;
  if (!predictions.joint_names.empty()) variables.push_back({"conv_joint_names", {}, predictions.joint_names});
  variables.push_back({"pred_joint_uvconf", JoinJointArray({predictions.uvconf}, path, "pred_joint_uvconf"), {}});
  WriteMatFile(path, variables);
}

}  // namespace handpose
