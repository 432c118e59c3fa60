// The 36 keypoints of the NYU Hand Pose Dataset on the hand model, and the bounding spheres they
// centre. Keypoint k sits on bone b(k): its rest position is the head of b in the file's raw mesh
// space plus an offset (model units), and it moves rigidly with b. The same sphere, of radius r(k),
// enters the interpenetration term P(C); spheres of one group (a finger, the thumb, the palm) never
// penalise each other. Definitions are those of the NYU fitting code (jonathantompson/ModelFit);
// ../shared/data/libhand/nyu_keypoints.csv lists the same numbers.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "handpose/model/load_skinned_mesh.h"

namespace handpose {

struct KeypointDefinition {
  std::string name;    // e.g. "F1_KNU3_A"
  std::string group;   // F1..F4, TH, PALM
  std::string bone;    // e.g. "finger1joint3"
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // model units, raw mesh space
  double radius = 0;   // model units
};

// The 36 NYU keypoints in dataset order.
const std::vector<KeypointDefinition>& NyuKeypointDefinitions();

// Reads definitions from a CSV file with the columns of nyu_keypoints.csv
// (index,name,group,bone,offset_x,offset_y,offset_z,radius). Errors name the file and line.
std::vector<KeypointDefinition> ReadKeypointDefinitions(const std::filesystem::path& path);

struct Keypoint {
  std::string name;
  std::string group;
  int joint = 0;                                    // skeleton joint it moves with
  Eigen::Vector3d local = Eigen::Vector3d::Zero();  // position in that joint's frame (mm)
  double radius_mm = 0;
};

// P(C) of posed keypoints: sum over sphere pairs of different groups of max(0, s (r_i + r_j) - d_ij),
// in mm (s the per-user scale). Zero without overlap, linear in the overlap.
double SphereOverlapPenalty(const std::vector<Keypoint>& keypoints, const std::vector<Eigen::Vector3d>& centres,
                            double scale = 1.0);

// P(C) with where it comes from: the total (SphereOverlapPenalty) and the pair of spheres that
// overlaps most (indices into keypoints; both 0 when nothing overlaps).
struct SphereOverlap {
  double total_mm = 0;
  double worst_mm = 0;
  std::size_t worst_first = 0;
  std::size_t worst_second = 0;
};
SphereOverlap MeasureSphereOverlap(const std::vector<Keypoint>& keypoints, const std::vector<Eigen::Vector3d>& centres,
                                   double scale = 1.0);

// Places the definitions on an imported mesh. Throws Error naming a keypoint whose bone is missing.
std::vector<Keypoint> PlaceKeypoints(const ImportedSkinnedMesh& mesh, const std::vector<KeypointDefinition>& definitions);

}  // namespace handpose
