#include "handpose/model/hand_keypoints.h"

#include <sstream>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"

namespace handpose {

const std::vector<KeypointDefinition>& NyuKeypointDefinitions() {
  // name, group, bone, offset (x, y, z), radius; model units of LibHand (1 unit = 58 mm).
  static const std::vector<KeypointDefinition> definitions = {
      {"F1_KNU3_A", "F1", "finger1joint3", {-0.1355, -0.00849999, -0.2875}, 0.086},
      {"F1_KNU3_B", "F1", "finger1joint3", {0.002, 0.007, -0.1205}, 0.108},
      {"F1_KNU2_A", "F1", "finger1joint2", {-0.13, 0.0305, -0.1975}, 0.126},
      {"F1_KNU2_B", "F1", "finger1joint2", {0.0295, 0.00149996, -0.0615}, 0.144},
      {"F1_KNU1_A", "F1", "finger1joint1", {-0.3195, 0.0315, -0.211}, 0.103},
      {"F1_KNU1_B", "F1", "finger1joint1", {0.0115, -0.0235, -0.1275}, 0.140},
      {"F2_KNU3_A", "F2", "finger2joint3", {-0.2615, -0.1135, -0.3965}, 0.104},
      {"F2_KNU3_B", "F2", "finger2joint3", {-0.126, -0.0245, -0.131}, 0.126},
      {"F2_KNU2_A", "F2", "finger2joint2", {-0.144, -0.00450001, -0.0855}, 0.153},
      {"F2_KNU2_B", "F2", "finger2joint2", {0.0705, 0.00400001, 0.03}, 0.162},
      {"F2_KNU1_A", "F2", "finger2joint1", {-0.3505, -0.0275, -0.281}, 0.121},
      {"F2_KNU1_B", "F2", "finger2joint1", {-0.002, -0.0635, -0.1945}, 0.140},
      {"F3_KNU3_A", "F3", "finger3joint3", {-0.157, -0.0285, -0.279}, 0.104},
      {"F3_KNU3_B", "F3", "finger3joint3", {-0.0195, 0.0375, 0.001}, 0.133},
      {"F3_KNU2_A", "F3", "finger3joint2", {-0.1665, 0.022, -0.205}, 0.162},
      {"F3_KNU2_B", "F3", "finger3joint2", {0.029, 0.0545, -0.0535}, 0.180},
      {"F3_KNU1_A", "F3", "finger3joint1", {-0.419, 0.0565, -0.044}, 0.130},
      {"F3_KNU1_B", "F3", "finger3joint1", {-0.0095, 0.0005, 0.0085}, 0.149},
      {"F4_KNU3_A", "F4", "finger4joint3", {-0.343, 0.012, -0.3445}, 0.095},
      {"F4_KNU3_B", "F4", "finger4joint3", {-0.144, 0.0295, -0.189}, 0.120},
      {"F4_KNU2_A", "F4", "finger4joint2", {-0.2485, 0.008, -0.172}, 0.153},
      {"F4_KNU2_B", "F4", "finger4joint2", {0.0, 0.0335, -0.0125}, 0.162},
      {"F4_KNU1_A", "F4", "finger4joint1", {-0.5595, -0.035, -0.0315}, 0.130},
      {"F4_KNU1_B", "F4", "finger4joint1", {-0.0325, -0.0405, 0.0}, 0.149},
      {"TH_KNU3_A", "TH", "finger5joint3", {-0.432, 0.0775, -0.104}, 0.104},
      {"TH_KNU3_B", "TH", "finger5joint3", {-0.066, 0.0950001, -0.038}, 0.171},
      {"TH_KNU2_A", "TH", "finger5joint2", {-0.341, 0.017, 0.0175}, 0.180},
      {"TH_KNU2_B", "TH", "finger5joint2", {-0.0335, 0.0585, 0.044}, 0.225},
      {"TH_KNU1_A", "TH", "finger5joint1", {-0.4485, -0.343, -0.115}, 0.252},
      {"TH_KNU1_B", "TH", "finger5joint1", {0.0, 0.0, 0.0}, 0.252},
      {"PALM_1", "PALM", "metacarpals", {-0.1, 0.305, -0.064}, 0.250},
      {"PALM_2", "PALM", "metacarpals", {-0.1, -0.305, -0.064}, 0.250},
      {"PALM_3", "PALM", "metacarpals", {-1.467, 0.0, 0.0}, 0.280},
      {"PALM_4", "PALM", "metacarpals", {-1.307, 0.4095, -0.2}, 0.280},
      {"PALM_5", "PALM", "metacarpals", {-0.986, 0.0, 0.0}, 0.300},
      {"PALM_6", "PALM", "metacarpals", {0.0, 0.0, 0.0}, 0.280},
  };
  return definitions;
}

std::vector<KeypointDefinition> ReadKeypointDefinitions(const std::filesystem::path& path) {
  std::istringstream text(ReadFileText(path));
  std::string line;
  std::vector<KeypointDefinition> definitions;
  int line_number = 0;
  while (std::getline(text, line)) {
    ++line_number;
    if (line_number == 1 || line.empty()) continue;  // header
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    if (fields.size() != 8) {
      ThrowFileError(path, "line " + std::to_string(line_number) + " has " + std::to_string(fields.size()) +
                               " fields, expected 8 (index,name,group,bone,offset_x,offset_y,offset_z,radius)");
    }
    KeypointDefinition definition{fields[1], fields[2], fields[3], {}, 0};
    try {
      std::size_t used = 0;
      for (int i = 0; i < 4; ++i) {
        const double value = std::stod(fields[static_cast<std::size_t>(4 + i)], &used);
        if (i < 3) definition.offset[i] = value; else definition.radius = value;
      }
    } catch (const std::exception&) {
      ThrowFileError(path, "line " + std::to_string(line_number) + ": offsets and radius must be numbers");
    }
    if (!definition.offset.allFinite() || !(definition.radius >= 0)) {
      ThrowFileError(path, "line " + std::to_string(line_number) + ": offsets must be finite and the radius >= 0");
    }
    definitions.push_back(definition);
  }
  if (definitions.empty()) ThrowFileError(path, "defines no keypoints");
  return definitions;
}

SphereOverlap MeasureSphereOverlap(const std::vector<Keypoint>& keypoints, const std::vector<Eigen::Vector3d>& centres,
                                   double scale) {
  CheckInput(centres.size() == keypoints.size(), "MeasureSphereOverlap", "one centre per keypoint is needed");
  SphereOverlap result;
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    for (std::size_t j = i + 1; j < keypoints.size(); ++j) {
      if (keypoints[i].group == keypoints[j].group) continue;
      const double overlap = scale * (keypoints[i].radius_mm + keypoints[j].radius_mm) - (centres[i] - centres[j]).norm();
      if (overlap <= 0) continue;
      result.total_mm += overlap;
      if (overlap > result.worst_mm) result = {result.total_mm, overlap, i, j};
    }
  }
  return result;
}

double SphereOverlapPenalty(const std::vector<Keypoint>& keypoints, const std::vector<Eigen::Vector3d>& centres,
                            double scale) {
  return MeasureSphereOverlap(keypoints, centres, scale).total_mm;
}

std::vector<Keypoint> PlaceKeypoints(const ImportedSkinnedMesh& mesh, const std::vector<KeypointDefinition>& definitions) {
  const Skeleton& skeleton = mesh.skinned.skeleton;
  std::vector<Eigen::Affine3d> rest;
  skeleton.ForwardKinematics(skeleton.RestLocalTransforms(), Eigen::Affine3d::Identity(), rest);
  std::vector<Keypoint> keypoints;
  for (const KeypointDefinition& definition : definitions) {
    std::string bone = definition.bone;
    int joint = skeleton.Find(bone);
    if (joint < 0) {
      for (char& c : bone) c = c == '.' ? '_' : c;
      joint = skeleton.Find(bone);
    }
    if (joint < 0) throw Error("keypoint " + definition.name + ": the skeleton has no bone '" + definition.bone + "'");
    // Head of the bone in the model frame plus the offset carried from raw mesh space.
    const Eigen::Vector3d head = rest[static_cast<std::size_t>(joint)].translation();
    const Eigen::Vector3d position =
        head + mesh.source_to_model.linear() * (definition.offset * mesh.millimetres_per_unit);
    keypoints.push_back({definition.name, definition.group, joint, rest[static_cast<std::size_t>(joint)].inverse() * position,
                         definition.radius * mesh.millimetres_per_unit});
  }
  return keypoints;
}

}  // namespace handpose
