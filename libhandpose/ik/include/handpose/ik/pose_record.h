// poses.jsonl: the poses the IK (fit-keypoints) and the real-time pipeline (track) write, one JSON
// object a line, one line a frame (docs/formats.md "poses.jsonl"):
//   {"frame": 1, "hand": 1, "side": "right", "coefficients": [42 numbers], "scale": 1.03, "thickness_offset_mm": 2.5,
//    "keypoints": [{"name": "F1_KNU3_A", "uvd": [u, v, d], "xyz": [x, y, z], "confidence": 0.9}, ...],
//    "objective": 12.5, "residual_px": 0.8, "residual_mm": 1.1, "timings_ms": {"swarm": 0.9, ...}}
// A frame without a pose is {"frame": 7, "has_pose": false, "note": "no hand: ..."}.
// keypoints are the 14 NYU evaluation joints in the label order (xyz in handpose's camera frame, y
// down, mm; uvd in pixels and mm); residual_mm is null where the frame had no 3D target. A line is a
// complete record or the file is bad: readers throw Error naming the file and line of a truncated
// line, a missing field, a wrong count or a non-finite number. "thickness_offset_mm" (the surface's
// thickness, hand_shape.h) is written where it is not 0 and read as 0 where it is missing; "side" (the
// hand the coefficients pose, "right" or "left": model/mirror_hand_model.h) is read as "right" where
// it is missing; "hand" (the hand's track id, track --hands) is read as 1 where it is missing. With
// several hands a frame has a line per hand, in increasing id. Writing is atomic.
#pragma once

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "handpose/core/joint_frames.h"
#include "handpose/model/hand_side.h"
#include "handpose/model/pose_coefficients.h"

namespace handpose {

struct PoseRecordKeypoint {
  std::string name;
  Eigen::Vector3d uvd = Eigen::Vector3d::Zero();
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  double confidence = 1.0;
};

struct PoseRecord {
  // 1-based frame number of the input.
  int frame = 1;
  // False for a frame without a pose (track found no hand, or could not read the frame); such a line
  // holds only frame, "has_pose": false and note, and the fields below are unset.
  bool has_pose = true;
  std::string note;
  // The hand's track id (>= 1; one hand: 1) and which hand it is (a left hand's coefficients are the
  // mirrored model's, hand_rig.h).
  int hand = 1;
  HandSide side = HandSide::kRight;
  PoseCoefficients coefficients = PoseCoefficients::Zero();
  double scale = 1.0;
  // The hand's surface moved this far along its normals (mm at scale 1, hand_shape.h): the shape the
  // pose was fitted with. Within (-10, 10).
  double thickness_mm = 0;
  std::vector<PoseRecordKeypoint> keypoints;
  // The IK objective at the pose, the mean image distance (px) of the fitted keypoints to all their
  // targets and the mean 3D distance (mm) to the 3D targets (NaN: none; null in the file), both
  // means weighted by the targets' confidences.
  double objective = 0;
  double residual_px = 0;
  double residual_mm = std::numeric_limits<double>::quiet_NaN();
  // Stage timings, in order (e.g. "targets", "swarm", "lm", "total").
  std::vector<std::pair<std::string, double>> timings_ms;
};

// Keypoints a record must hold (the 14 NYU evaluation joints).
inline constexpr int kPoseRecordKeypointCount = 14;
// The largest frame number a record may hold (a billion frames: 385 days at 30 Hz).
inline constexpr long long kMaxPoseRecordFrame = 1'000'000'000;

// One line of JSON (without the newline). Throws Error on a record with non-finite numbers or the
// wrong keypoint count.
std::string PoseRecordToJsonLine(const PoseRecord& record);
// Parses one line; errors read "path: line N: what".
PoseRecord ParsePoseRecordLine(const std::string& line, const std::filesystem::path& path, int line_number);

// Whole files: every non-empty line a record, written atomically.
void WritePoseRecords(const std::filesystem::path& path, const std::vector<PoseRecord>& records);
std::vector<PoseRecord> ReadPoseRecords(const std::filesystem::path& path);

// A record of a frame without a pose.
PoseRecord MissingPoseRecord(int frame, const std::string& note);
// The record's keypoints as a 14 x 3 (u, v, d) frame; all NaN for a record without a pose.
JointFrame PoseRecordUvd(const PoseRecord& record);
// The records' keypoints as (u, v, d) frames for the evaluation, indexed by frame number: entry f - 1
// is frame f, for frames 1 to max(frames, the last record's frame); frames without a record or
// without a pose are NaN, which the evaluation counts as missing. Throws Error for a frame with
// several hands (choose one with SelectPoseRecords).
JointFrames PoseRecordsUvd(const std::vector<PoseRecord>& records, int frames = 0);
// The records of one hand, by its track id and/or its side (nullopt: any), and the frames without a
// pose; a frame whose hands are all left out becomes a frame without a pose.
std::vector<PoseRecord> SelectPoseRecords(const std::vector<PoseRecord>& records, std::optional<int> hand,
                                          std::optional<HandSide> side);

}  // namespace handpose
