#include "handpose/synth/synthesize_dataset.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "handpose/core/camera_file.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/json_error_text.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/core/png_io.h"
#include "handpose/model/mirror_hand_model.h"
#include "handpose/model/mirror_pose_coefficients.h"
#include "handpose/model/pose_file.h"
#include "handpose/model/scale_finger_lengths.h"
#include "handpose/model/thicken_hand_mesh.h"
#include "handpose/render/depth_renderer.h"

namespace handpose {
namespace {

// A frame file left by an earlier run, decoded, if it is whole at the camera's size; one that is not
// (truncated or damaged after it was written) is made again on resume.
std::optional<cv::Mat> ReadWholeFrameFile(const std::filesystem::path& path, const CameraIntrinsics& camera) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  try {
    cv::Mat image = ReadPng(path);
    if (image.cols != camera.width || image.rows != camera.height) return std::nullopt;
    return image;
  } catch (const Error&) {
    return std::nullopt;
  }
}

// Streams of the seed (Rng(seed, stream)): one for the poses, one for the room, one for the users, and
// one per frame and camera for the sensor.
constexpr std::uint64_t kPoseStream = 0;
constexpr std::uint64_t kSceneStream = 1;
constexpr std::uint64_t kUserStream = 2;
constexpr std::uint64_t kSecondHandPoseStream = 3;
constexpr std::uint64_t kFirstSensorStream = 1000;
constexpr std::uint64_t kColorSubstream = 1;

// FNV-1a over raw bytes: a fingerprint of what a dataset's frames are made from, not a security hash.
class Fingerprint {
 public:
  void Add(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) hash_ = (hash_ ^ p[i]) * 1099511628211ull;
  }
  template <typename T>
  void Add(const T& value) {
    Add(&value, sizeof(T));
  }
  std::string Hex() const {
    char text[17];
    std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

// What a folder's frames are made from: the model's rest mesh and skin, every pose, the users, and
// the switches of the command line. A resumed run must match it, or it would mix two datasets.
nlohmann::json SynthRecipe(const HandModel& model, const SynthOptions& options, const std::vector<PoseCoefficients>& poses,
                           const std::vector<PoseCoefficients>& second_poses, const std::vector<SynthUser>& users) {
  Fingerprint fingerprint;
  const SkinnedMesh& mesh = model.mesh();
  const Eigen::Matrix3Xf rest = RestPositions(mesh);
  fingerprint.Add(rest.data(), sizeof(float) * static_cast<std::size_t>(rest.size()));
  const Eigen::Matrix3Xi triangles = Triangles(mesh);
  fingerprint.Add(triangles.data(), sizeof(int) * static_cast<std::size_t>(triangles.size()));
  for (const auto& influences : mesh.influences) {
    for (const BoneInfluence& influence : influences) {
      fingerprint.Add(influence.joint);
      fingerprint.Add(influence.weight);
    }
  }
  for (const Joint& joint : mesh.skeleton.joints()) {
    fingerprint.Add(joint.parent);
    fingerprint.Add(joint.rest_local.matrix().data(), sizeof(double) * 16);
    fingerprint.Add(joint.inverse_bind.matrix().data(), sizeof(double) * 16);
  }
  for (const PoseCoefficients& pose : poses) fingerprint.Add(pose.data(), sizeof(double) * pose.size());
  for (const PoseCoefficients& pose : second_poses) fingerprint.Add(pose.data(), sizeof(double) * pose.size());
  nlohmann::json users_json = nlohmann::json::array();
  for (const SynthUser& user : users) users_json.push_back(SynthUserToJson(user));
  const std::string users_text = users_json.dump();
  fingerprint.Add(users_text.data(), users_text.size());
  nlohmann::json switches_json{{"cameras", options.cameras},
                                              {"hand_in_every_view", options.hand_in_every_view},
                                              {"seed", options.seed},
                                              {"zero_background", options.sensor.zero_background},
                                              {"body", options.scene.body},
                                              {"color", options.color},
                                              {"wrist_margin_mm", options.wrist_margin_mm}};
  // Named only for a left hand or two hands, so that folders made before those existed still resume.
  if (options.side == HandSide::kLeft) switches_json["side"] = "left";
  if (options.hands == 2) {
    switches_json["hands"] = 2;
    switches_json["min_hand_gap_mm"] = options.min_hand_gap_mm;
    switches_json["shown_hand"] = options.shown_hand;
    switches_json["second_hand_away_share"] = options.second_hand_away_share;
  }
  const std::string switches = switches_json.dump();
  fingerprint.Add(switches.data(), switches.size());
  return {{"frames", options.frames}, {"cameras", options.cameras}, {"seed", options.seed},
          {"users", options.users},   {"sequence", options.sequence}, {"model_vertices", mesh.vertex_count()},
          {"fingerprint", fingerprint.Hex()}};
}

// Refuses to resume into a folder whose frames were made from another recipe, and records the recipe
// of this run before its first frame.
void ClaimOutputFolder(const std::filesystem::path& folder, const nlohmann::json& recipe) {
  const std::filesystem::path recipe_path = folder / "synth_recipe.json";
  std::error_code ec;
  if (std::filesystem::exists(recipe_path, ec)) {
    nlohmann::json existing;
    try {
      existing = nlohmann::json::parse(ReadFileText(recipe_path));
    } catch (const nlohmann::json::exception& e) {
      ThrowFileError(recipe_path, std::string("is not valid JSON: ") + JsonErrorText(e));
    }
    if (existing != recipe) {
      ThrowFileError(recipe_path, "the folder holds frames of other settings (model, seed, frames, users or switches): "
                                  "use another folder, or empty this one");
    }
    return;
  }
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    // Another shard may have claimed the folder and written frames since the look above.
    if ((name.rfind("depth_", 0) == 0 || name.rfind("mask_", 0) == 0) && !std::filesystem::exists(recipe_path, ec)) {
      ThrowFileError(folder, "holds frames without a synth_recipe.json (their settings are unknown): "
                             "use another folder, or empty this one");
    }
  }
  if (std::filesystem::exists(recipe_path, ec)) return ClaimOutputFolder(folder, recipe);
  // Shards claiming the folder at once write the same recipe.
  WriteFileAtomically(recipe_path, recipe.dump(2) + "\n");
}

// Refuses the merge of a folder in which frames are missing or damaged, naming their shards.
void CheckEveryShardFinished(const std::filesystem::path& folder, const std::vector<int>& missing, int frames, int shards) {
  if (missing.empty()) return;
  std::string text;
  int unfinished = 0;
  for (int k = 1; k <= shards; ++k) {
    const FrameRange range = SynthShardFrames(frames, k, shards);
    const auto first = std::lower_bound(missing.begin(), missing.end(), range.first);
    const auto end = std::lower_bound(missing.begin(), missing.end(), range.end);
    if (first == end) continue;
    ++unfinished;
    text += (text.empty() ? "" : "; ") + std::string("shard ") + std::to_string(k) + "/" + std::to_string(shards) + " (frames " +
            std::to_string(range.first + 1) + "-" + std::to_string(range.end) + ") lacks " + std::to_string(end - first) +
            (end - first == 1 ? " frame" : " frames") + ", the first " + std::to_string(*first + 1);
  }
  ThrowFileError(folder, "cannot be merged: " + text + " (missing or damaged files; rerun " +
                             (unfinished == 1 ? "that shard" : "those shards") + ", then the merge)");
}

cv::Mat RenderHand(DepthRenderer& renderer, const PoseCoefficients& pose, double scale, const Camera& camera,
                   const Eigen::Isometry3d& camera_from_world) {
  TileLayout layout;
  layout.camera = camera.intrinsics;
  layout.camera_from_model = camera_from_world;
  layout.tiles_per_row = 1;
  renderer.RenderTiles(std::span<const PoseCoefficients>(&pose, 1), scale, layout);
  return renderer.ReadTiles();
}

// Removes from the hand mask the pixels more than margin_mm past the wrist crease: the model's forearm
// stub is the arm's, not the hand's (the NYU labels and the paper's masks end at the wrist). wrist and
// forearm (the normal of the wrist crease, pointing away from the hand) are in this camera's frame.
void CutMaskAtWrist(cv::Mat& hand_mask, const cv::Mat& depth, const CameraIntrinsics& camera, const Eigen::Vector3d& wrist,
                    const Eigen::Vector3d& forearm, double margin_mm) {
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      if (!hand_mask.at<std::uint8_t>(v, u)) continue;
      const Eigen::Vector3d p = UvdToXyz(camera, Eigen::Vector3d(u, v, depth.at<float>(v, u)));
      if ((p - wrist).dot(forearm) > margin_mm) hand_mask.at<std::uint8_t>(v, u) = 0;
    }
  }
}

// One hand of a frame: its model at the user's shape, pose and scale, its keypoints, and where its
// wrist, wrist crease and shoulder are (camera 1's frame).
struct PlacedHand {
  const HandModel* model = nullptr;
  const PoseCoefficients* pose = nullptr;
  double scale = 1;
  std::vector<Eigen::Vector3d> keypoints;
  Eigen::Vector3d wrist, wrist_crease, forearm, shoulder;
};

PlacedHand PlaceHand(const HandModel& model, const PoseCoefficients& pose, const SynthUser& user, int carpals,
                     std::vector<RigidTransform<double>>& pose_joints) {
  PlacedHand hand;
  hand.model = &model;
  hand.pose = &pose;
  hand.scale = user.scale;
  hand.keypoints = model.KeypointPositions(pose, user.scale);
  model.rig().Pose(pose.data(), user.scale, pose_joints);
  hand.wrist = pose_joints[static_cast<std::size_t>(carpals)].translation;
  hand.forearm = pose_joints[static_cast<std::size_t>(carpals)].linear.col(1).normalized();
  const Eigen::Vector3d elbow = hand.wrist + user.arm.forearm_length_mm * hand.forearm;
  // The wrist crease: the plane through the wrist joint halfway between the forearm's axis and the
  // hand's (wrist to the keypoints' mean), so a flexed wrist does not cut into the palm.
  Eigen::Vector3d keypoint_mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : hand.keypoints) keypoint_mean += p / static_cast<double>(hand.keypoints.size());
  hand.wrist_crease = (hand.forearm - (keypoint_mean - hand.wrist).normalized()).normalized();
  hand.shoulder = elbow + Eigen::Vector3d(elbow.x() > 0 ? 120 : -120, -220, 220);
  hand.shoulder.z() = std::max(hand.shoulder.z(), hand.wrist.z() + 250);
  return hand;
}

// The shown hands of a frame (null: not drawn) rendered into one depth map (0 = nothing), the nearer
// where they overlap; second_wins marks where the second hand is the one seen.
cv::Mat RenderHands(const std::array<DepthRenderer*, 2>& renderers, const std::array<const PlacedHand*, 2>& hands,
                    const Camera& camera, const Eigen::Isometry3d& camera_from_world, cv::Mat& second_wins) {
  cv::Mat depth(camera.intrinsics.height, camera.intrinsics.width, CV_32FC1, cv::Scalar(0));
  second_wins = cv::Mat(depth.size(), CV_8UC1, cv::Scalar(0));
  for (std::size_t i = 0; i < hands.size(); ++i) {
    if (hands[i] == nullptr) continue;
    const cv::Mat rendered = RenderHand(*renderers[i], *hands[i]->pose, hands[i]->scale, camera, camera_from_world);
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const float a = depth.at<float>(v, u), b = rendered.at<float>(v, u);
        if (b > 0 && (a <= 0 || b < a)) {
          depth.at<float>(v, u) = b;
          second_wins.at<std::uint8_t>(v, u) = i == 1 ? 255 : 0;
        }
      }
    }
  }
  return depth;
}

// The second hand's absences (SynthOptions::second_hand_away_share), on its poses as drawn (on the
// first hand's side of x = 0, mirrored later): its root eases out to 200 mm past the view's edge at
// its depth, on the side away from the first hand (x falling), stays out for the middle third of
// the absence and eases back; independent poses are out on their own.
void SendSecondHandAway(const SynthOptions& options, const std::vector<int>& user_frames, Rng& rng,
                        std::vector<PoseCoefficients>& poses) {
  if (options.second_hand_away_share <= 0) return;
  const auto out_of_view_x = [&](const PoseCoefficients& pose) {
    return -(pose[coeff::kPositionZ] * options.camera.cx / options.camera.fx + 200);
  };
  std::size_t first = 0;
  for (const int count : user_frames) {
    if (!options.sequence) {
      for (int f = 0; f < count; ++f) {
        PoseCoefficients& pose = poses[first + static_cast<std::size_t>(f)];
        if (rng.Uniform() < options.second_hand_away_share) pose[coeff::kPositionX] = out_of_view_x(pose);
      }
    } else {
      const int away = static_cast<int>(std::lround(options.second_hand_away_share * count));
      const int start = away > 0 ? static_cast<int>(rng.UniformIndex(static_cast<std::size_t>(count - away + 1))) : 0;
      for (int f = 0; f < away; ++f) {
        const double t = (f + 0.5) / away;  // 0..1 over the absence
        const double ramp = std::clamp(std::min(t, 1 - t) * 3, 0.0, 1.0);  // out by the first third
        const double s = ramp * ramp * (3 - 2 * ramp);  // smoothstep
        PoseCoefficients& pose = poses[first + static_cast<std::size_t>(start + f)];
        pose[coeff::kPositionX] += s * (out_of_view_x(pose) - pose[coeff::kPositionX]);
      }
    }
    first += static_cast<std::size_t>(count);
  }
}

// The nearer of two depth maps (0 = nothing), and where the first one wins.
cv::Mat Composite(const cv::Mat& hand, const cv::Mat& scene, cv::Mat& hand_mask) {
  cv::Mat depth = scene.clone();
  hand_mask = cv::Mat(hand.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < hand.rows; ++v) {
    for (int u = 0; u < hand.cols; ++u) {
      const float h = hand.at<float>(v, u), s = scene.at<float>(v, u);
      if (h > 0 && (s <= 0 || h <= s)) {
        depth.at<float>(v, u) = h;
        hand_mask.at<std::uint8_t>(v, u) = 255;
      }
    }
  }
  return depth;
}

}  // namespace

SynthOptions::SynthOptions() : camera(NyuCameraIntrinsics()) {}

void SynthOptions::Check() const {
  CheckInput(!out.empty(), "synth", "an output folder is needed");
  CheckInput(frames >= 1, "synth", "frames must be >= 1");
  CheckInput(cameras >= 1 && cameras <= 3, "synth", "cameras must be 1, 2 or 3");
  CheckInput(wrist_margin_mm >= 0 && wrist_margin_mm <= 100, "synth", "wrist_margin_mm must lie in [0, 100]");
  CheckInput(users >= 1 && users <= frames, "synth", "users must lie in [1, frames]");
  CheckInput(hands == 1 || hands == 2, "synth", "hands must be 1 or 2");
  CheckInput(second_hand_away_share >= 0 && second_hand_away_share < 1, "synth",
             "second_hand_away_share must lie in [0, 1)");
  CheckInput(shown_hand == 0 || (hands == 2 && (shown_hand == 1 || shown_hand == 2)), "synth",
             "shown_hand must be 0, or with two hands 1 or 2");
  CheckInput(std::isfinite(min_hand_gap_mm) && min_hand_gap_mm >= 0 && min_hand_gap_mm <= 1000, "synth",
             "min_hand_gap_mm must lie in [0, 1000]");
  CheckInput(shards >= 1 && shards <= frames && shard >= 1 && shard <= shards, "synth",
             "the shard must be k/n with 1 <= k <= n <= frames");
  user_shape.Check();
  camera.Check();
  poses.Check();
  scene.Check();
  sensor.Check();
  color_frame.Check();
}

int SynthUserOfFrame(int frame, int frames, int users) {
  return static_cast<int>(static_cast<std::int64_t>(frame) * users / frames);
}

FrameRange SynthShardFrames(int frames, int shard, int shards) {
  return {static_cast<int>(static_cast<std::int64_t>(shard - 1) * frames / shards),
          static_cast<int>(static_cast<std::int64_t>(shard) * frames / shards)};
}

Camera SynthCamera(const CameraIntrinsics& intrinsics, int k, double distance_mm) {
  CheckInput(k >= 1 && k <= 3, "SynthCamera", "cameras are numbered 1 to 3");
  Camera camera;
  camera.name = "camera" + std::to_string(k);
  camera.intrinsics = intrinsics;
  const double angle = k == 1 ? 0.0 : (k == 2 ? -0.785398 : 0.785398);
  const Eigen::Vector3d pivot(0, 0, distance_mm);
  // reference_from_camera: rotate about the vertical (y) axis through the pivot.
  camera.camera_to_reference = Eigen::Translation3d(pivot) * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) *
                               Eigen::Translation3d(-pivot);
  return camera;
}

SynthReport SynthesizeDataset(const HandModel& base_model, const SynthOptions& options, const ProgressCallback& progress) {
  options.Check();
  std::error_code ec;
  std::filesystem::create_directories(options.out, ec);
  if (ec) ThrowFileError(options.out, "cannot create the output folder: " + ec.message());
  RemoveDeadWritersTemporaries(options.out);  // of a run killed mid-write

  // The users and the poses.
  SynthReport report;
  report.frames = options.frames;
  report.cameras = options.cameras;
  Rng user_rng(options.seed, kUserStream);
  for (int u = 0; u < options.users; ++u) report.users.push_back(DrawSynthUser(options.user_shape, user_rng));
  Rng pose_rng(options.seed, kPoseStream);
  PoseGeneratorOptions pose_options = options.poses;
  if (!pose_options.forearm_direction) {
    const int forearm_joint = base_model.mesh().skeleton.Require("carpals", "synth");
    pose_options.forearm_direction = [&base_model, forearm_joint](const PoseCoefficients& pose) {
      std::vector<RigidTransform<double>> joints;
      base_model.rig().Pose(pose.data(), 1.0, joints);
      return Eigen::Vector3d(joints[static_cast<std::size_t>(forearm_joint)].linear.col(1));
    };
  }
  if (!pose_options.sphere_overlap) {
    // Scale-free: radii and distances scale alike, so the base model at scale 1 speaks for every user.
    pose_options.sphere_overlap = [&base_model](const PoseCoefficients& pose) { return base_model.InterpenetrationPenalty(pose); };
  }
  std::vector<Camera> cameras;
  for (int k = 1; k <= options.cameras; ++k) cameras.push_back(SynthCamera(options.camera, k));
  if (options.cameras > 1 && options.hand_in_every_view && !pose_options.position_allowed) {
    pose_options.position_allowed = [&cameras, &pose_options](const Eigen::Vector3d& position) {
      constexpr double kMargin = 0.15;  // of the image, as camera 1's positions are drawn
      for (const Camera& camera : cameras) {
        const Eigen::Vector3d uvd = XyzToUvd(camera.intrinsics, camera.camera_to_reference.inverse() * position);
        const CameraIntrinsics& image = camera.intrinsics;
        if (uvd.z() < pose_options.min_depth_mm || uvd.z() > pose_options.max_depth_mm) return false;
        if (uvd.x() < kMargin * image.width || uvd.x() > (1 - kMargin) * image.width) return false;
        if (uvd.y() < kMargin * image.height || uvd.y() > (1 - kMargin) * image.height) return false;
      }
      return true;
    };
  }
  if (options.hands == 2) {
    // Both hands' roots are drawn on one side of x = 0, the second then mirrored over (below).
    const double limit = -options.min_hand_gap_mm / 2;
    pose_options.position_allowed = [inner = pose_options.position_allowed, limit](const Eigen::Vector3d& position) {
      return position.x() < limit && (!inner || inner(position));
    };
  }
  std::vector<int> user_frames(static_cast<std::size_t>(options.users), 0);
  for (int f = 0; f < options.frames; ++f) ++user_frames[static_cast<std::size_t>(SynthUserOfFrame(f, options.frames, options.users))];
  // A hand's poses, user by user: a motion of its own each, or independent poses.
  const auto draw_poses = [&](Rng& rng) {
    std::vector<PoseCoefficients> drawn;
    for (const int count : user_frames) {
      if (options.sequence) {
        const std::vector<PoseCoefficients> motion = RandomHandMotion(pose_options, options.camera, count, rng);
        drawn.insert(drawn.end(), motion.begin(), motion.end());
      } else {
        for (int f = 0; f < count; ++f) drawn.push_back(RandomHandPose(pose_options, options.camera, rng));
      }
    }
    return drawn;
  };
  std::vector<PoseCoefficients> poses = draw_poses(pose_rng), second_poses;
  if (options.hands == 2) {
    Rng second_rng(options.seed, kSecondHandPoseStream);
    second_poses = draw_poses(second_rng);
    SendSecondHandAway(options, user_frames, second_rng, second_poses);
  }

  // A left hand's poses are the right hand's drawn as above, mirrored (mirror_pose_coefficients.h):
  // the same distribution seen in a mirror, the checks above being mirror-symmetric. The second hand
  // is the other side.
  const HandModel sided_model = HandModelForSide(base_model, options.side);
  const HandModel second_sided_model = HandModelForSide(base_model, OtherHandSide(options.side));
  if (options.side != base_model.side()) {
    for (PoseCoefficients& pose : poses) pose = MirrorPoseCoefficients(pose);
  }
  if (second_sided_model.side() != base_model.side()) {
    for (PoseCoefficients& pose : second_poses) pose = MirrorPoseCoefficients(pose);
  }

  ClaimOutputFolder(options.out, SynthRecipe(base_model, options, poses, second_poses, report.users));
  const int carpals = base_model.mesh().skeleton.Require("carpals", "synth");

  // The model and its renderer follow the user (frames of a user are contiguous).
  const EglContext context;
  int current_user = -1;
  HandModel model = sided_model, second_model = second_sided_model;
  std::unique_ptr<DepthRenderer> renderer, second_renderer;
  const Eigen::Isometry3d projector_offset(Eigen::Translation3d(-options.sensor.baseline_mm, 0, 0));
  Rng scene_rng(options.seed, kSceneStream);
  // The room stays; the person moves with the hand (shoulder behind the wrist).
  const Scene room = RandomRoom(options.scene, options.poses.max_depth_mm + 300, scene_rng);

  NyuJointData joints;
  joints.joint_names = NyuJointNames();
  joints.joint_uvd.assign(static_cast<std::size_t>(options.cameras), JointFrames());
  joints.joint_xyz.assign(static_cast<std::size_t>(options.cameras), JointFrames());
  NyuJointData second_joints = joints;
  std::vector<RigidTransform<double>> pose_joints;
  double hand_pixels = 0;
  // The frames this run renders (none in a merge), and those a merge finds missing or damaged.
  const FrameRange rendered = options.merge_shards ? FrameRange{} : SynthShardFrames(options.frames, options.shard, options.shards);
  std::vector<int> missing;
  for (int f = 0; f < options.frames; ++f) {
    const bool renders = f >= rendered.first && f < rendered.end;
    const int user_index = SynthUserOfFrame(f, options.frames, options.users);
    const SynthUser& user = report.users[static_cast<std::size_t>(user_index)];
    const SynthUser& second_user = report.users[static_cast<std::size_t>((user_index + 1) % options.users)];
    if (user_index != current_user) {
      current_user = user_index;
      renderer.reset();
      second_renderer.reset();
      model = ScaleFingerLengths(sided_model, user.finger_lengths);
      if (user.thickness_offset_mm != 0) model = ThickenHandMesh(model, user.thickness_offset_mm);
      if (options.hands == 2) {
        second_model = ScaleFingerLengths(second_sided_model, second_user.finger_lengths);
        if (second_user.thickness_offset_mm != 0) second_model = ThickenHandMesh(second_model, second_user.thickness_offset_mm);
      }
    }
    const PlacedHand first = PlaceHand(model, poses[static_cast<std::size_t>(f)], user, carpals, pose_joints);
    std::optional<PlacedHand> second;
    if (options.hands == 2) {
      second = PlaceHand(second_model, second_poses[static_cast<std::size_t>(f)], second_user, carpals, pose_joints);
    }
    Scene scene = room;
    const std::array<const PlacedHand*, 2> hands = {&first, second ? &*second : nullptr};
    // The hands drawn: both, or with shown_hand the one (the other's truth is still written).
    const std::array<const PlacedHand*, 2> shown = {options.shown_hand == 2 ? nullptr : hands[0],
                                                    options.shown_hand == 1 ? nullptr : hands[1]};
    for (const PlacedHand* hand : shown) {
      if (hand == nullptr) continue;
      AddArm(scene, hand->wrist, hand->forearm, hand->shoulder, hand == &first ? user.arm : second_user.arm);
      if (options.scene.body) AddBody(scene, hand->shoulder);
    }

    for (int k = 1; k <= options.cameras; ++k) {
      const Camera& camera = cameras[static_cast<std::size_t>(k - 1)];
      const Eigen::Isometry3d camera_from_world(camera.camera_to_reference.inverse().matrix());
      // Ground-truth keypoints in this camera.
      for (const PlacedHand* hand : hands) {
        if (hand == nullptr) continue;
        JointFrame uvd(kNyuJointCount, 3), xyz(kNyuJointCount, 3);
        for (int j = 0; j < kNyuJointCount; ++j) {
          const Eigen::Vector3d p = camera_from_world * hand->keypoints[static_cast<std::size_t>(j)];
          xyz.row(j) = NyuXyzFromCameraXyz(p).transpose();
          uvd.row(j) = XyzToUvd(camera.intrinsics, p).transpose();
        }
        NyuJointData& truth = hand == &first ? joints : second_joints;
        truth.joint_uvd[static_cast<std::size_t>(k - 1)].push_back(uvd);
        truth.joint_xyz[static_cast<std::size_t>(k - 1)].push_back(xyz);
      }

      const std::filesystem::path depth_path = options.out / DatasetFrameFileName(FrameKind::kDepth, k, f + 1);
      const std::filesystem::path mask_path = options.out / DatasetFrameFileName(FrameKind::kMask, k, f + 1);
      const std::filesystem::path rgb_path = options.out / DatasetFrameFileName(FrameKind::kRgb, k, f + 1);
      if (!renders && !options.merge_shards) continue;  // another shard's
      const std::optional<cv::Mat> kept_mask = ReadWholeFrameFile(mask_path, camera.intrinsics);
      if (kept_mask && ReadWholeFrameFile(depth_path, camera.intrinsics) &&
          (!options.color || ReadWholeFrameFile(rgb_path, camera.intrinsics))) {
        // Resume: the frame stays, and counts in the report as it did when it was made.
        hand_pixels += cv::countNonZero(*kept_mask);
        continue;
      }
      if (!renders) {
        if (missing.empty() || missing.back() != f) missing.push_back(f);
        continue;
      }
      if (!renderer) renderer = std::make_unique<DepthRenderer>(context, model, FullFrameRendererOptions());
      if (second && !second_renderer) {
        second_renderer = std::make_unique<DepthRenderer>(context, second_model, FullFrameRendererOptions());
      }
      const std::array<DepthRenderer*, 2> renderers = {renderer.get(), second_renderer.get()};

      cv::Mat hand_mask, second_wins;
      const cv::Mat truth = Composite(RenderHands(renderers, shown, camera, camera_from_world, second_wins),
                                      RaycastScene(scene, camera.intrinsics, camera_from_world), hand_mask);
      // Each hand's mask ends at its own wrist.
      cv::Mat second_mask = hand_mask & second_wins;
      hand_mask.setTo(0, second_wins);
      for (std::size_t i = 0; i < shown.size(); ++i) {
        if (shown[i] == nullptr) continue;
        CutMaskAtWrist(i == 0 ? hand_mask : second_mask, truth, camera.intrinsics, camera_from_world * shown[i]->wrist,
                       camera_from_world.linear() * shown[i]->wrist_crease, options.wrist_margin_mm);
      }
      hand_mask |= second_mask;
      const Eigen::Isometry3d projector_from_world = projector_offset * camera_from_world;
      cv::Mat unused_mask, unused_wins;
      const cv::Mat projector = Composite(RenderHands(renderers, shown, camera, projector_from_world, unused_wins),
                                          RaycastScene(scene, camera.intrinsics, projector_from_world), unused_mask);
      const cv::Mat shadow = ProjectorShadow(truth, projector, camera.intrinsics, options.sensor.baseline_mm);
      Rng sensor_rng(options.seed, kFirstSensorStream + static_cast<std::uint64_t>(f) * 3 + static_cast<std::uint64_t>(k - 1));
      const cv::Mat depth = ApplySensorModel(truth, shadow, hand_mask, camera.intrinsics, options.sensor, sensor_rng);
      if (options.color) {
        // Its own stream (split from a fresh copy of the sensor's), so colour leaves depth unchanged.
        Rng color_rng = Rng(options.seed, kFirstSensorStream + static_cast<std::uint64_t>(f) * 3 + static_cast<std::uint64_t>(k - 1))
                            .Split(kColorSubstream);
        WritePng(rgb_path, RenderColorFrame(truth, hand_mask, camera.intrinsics, options.color_frame, color_rng));
      }
      hand_mask.setTo(0, depth == 0);
      hand_pixels += cv::countNonZero(hand_mask);
      WriteDepthPng(depth_path, depth, DepthPngEncoding::kNyuPacked);
      WritePng(mask_path, hand_mask);
      ++report.frames_written;
    }
    if (progress && (options.merge_shards || renders)) {
      progress(options.merge_shards ? f + 1 : f + 1 - rendered.first,
               options.merge_shards ? options.frames : rendered.end - rendered.first);
    }
  }
  if (!options.merge_shards && options.shards > 1) {  // the summary files are the merge's
    report.mean_hand_pixels = hand_pixels / (static_cast<double>(rendered.end - rendered.first) * options.cameras);
    return report;
  }
  CheckEveryShardFinished(options.out, missing, options.frames, options.shards);
  WriteNyuJointData(options.out / kJointDataFileName, joints);
  WritePoseFile(options.out / "coefficients.txt", poses);
  if (options.hands == 2) {
    WriteNyuJointData(options.out / "joint_data_hand2.mat", second_joints);
    WritePoseFile(options.out / "coefficients_hand2.txt", second_poses);
  }
  WriteCameraRigFile(options.out / "cameras.json", cameras);
  // Each user's run of frames (SynthUserOfFrame rises with the frame), in one pass.
  std::vector<int> first_frame(static_cast<std::size_t>(options.users), -1), last_frame(first_frame);
  for (int f = 0; f < options.frames; ++f) {
    const std::size_t u = static_cast<std::size_t>(SynthUserOfFrame(f, options.frames, options.users));
    if (first_frame[u] < 0) first_frame[u] = f + 1;
    last_frame[u] = f + 1;
  }
  nlohmann::json users_json = nlohmann::json::array();
  for (int u = 0; u < options.users; ++u) {
    nlohmann::json user = SynthUserToJson(report.users[static_cast<std::size_t>(u)]);
    user["first_frame"] = first_frame[static_cast<std::size_t>(u)];
    user["last_frame"] = last_frame[static_cast<std::size_t>(u)];
    users_json.push_back(user);
  }
  nlohmann::json manifest = {
      {"format", "handpose-synth"}, {"version", 2},          {"frames", options.frames},
      {"cameras", options.cameras}, {"seed", options.seed},  {"sequence", options.sequence},
      {"side", HandSideName(options.side)},
      {"wrist_margin_mm", options.wrist_margin_mm},
      {"users", users_json},        {"camera_file", "cameras.json"},
      {"depth", "depth_<camera>_<frame:07d>.png (NYU packed RGB, mm)"},
      {"mask", "mask_<camera>_<frame:07d>.png (8-bit, 255 = hand)"},
      {"keypoints", "joint_data.mat"}, {"coefficients", "coefficients.txt"}};
  if (options.color) manifest["color"] = "rgb_<camera>_<frame:07d>.png (8-bit RGB, the hand painted red)";
  if (options.hands == 2) {
    manifest["hands"] = 2;
    manifest["shown_hand"] = options.shown_hand;
    manifest["second_hand"] = {{"side", HandSideName(OtherHandSide(options.side))},
                               {"keypoints", "joint_data_hand2.mat"},
                               {"coefficients", "coefficients_hand2.txt"},
                               {"away_share", options.second_hand_away_share},
                               {"users", "the next user's (wrapping around)"}};
  }
  WriteFileAtomically(options.out / "manifest.json", manifest.dump(2) + "\n");
  // Over every frame, kept or made: a resumed dataset reports what an uninterrupted run would.
  report.mean_hand_pixels = hand_pixels / (static_cast<double>(options.frames) * options.cameras);
  report.complete = true;
  return report;
}

}  // namespace handpose
