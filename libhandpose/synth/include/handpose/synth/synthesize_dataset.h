// Writes a synthetic dataset with full ground truth in handpose's dataset layout (NYU-compatible
// names, docs/formats.md "Synthetic dataset"): for each frame and camera a depth PNG (NYU packed) and
// a hand mask PNG (the hand up to the wrist: the model's forearm stub counts as arm), optionally a
// colour PNG of the hand painted red, joint_data.mat with the 36 keypoints of every camera in uvd and xyz,
// coefficients.txt with the 42 coefficients of every frame, cameras.json and manifest.json.
//
// One or more users (synth_user.h: hand scale, finger lengths, arm; frames split into equal contiguous
// blocks, one a user, so a sequence stays smooth within a user), in a random room
// (scene.h), seen by 1-3 cameras 45 degrees apart around the hand's working volume, each with the
// structured-light sensor model (sensor_model.h). Every random step derives from the seed, so a seed
// gives byte-identical files; frames already written are kept when a run is repeated (resume).
//
// Shards: a large set is made in parts, e.g. as the tasks of a cluster's array job (docs/cluster.md).
// Every shard draws all the poses and users (cheap) and renders its own contiguous block of frames
// into the shared folder; the frames' random streams derive from (seed, frame), so the blocks are
// the frames one run makes. The summary files (joint_data.mat, coefficients.txt, cameras.json,
// manifest.json, which marks a finished set) are written by a run that covers every frame: one
// without shards, or the merge, which renders nothing, checks that every frame of every shard is
// there and whole, and names the shards that are not.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "handpose/core/camera.h"
#include "handpose/core/progress.h"
#include "handpose/model/hand_model.h"
#include "handpose/synth/pose_generator.h"
#include "handpose/synth/render_color_frame.h"
#include "handpose/synth/scene.h"
#include "handpose/synth/sensor_model.h"
#include "handpose/synth/synth_user.h"

namespace handpose {

struct SynthOptions {
  std::filesystem::path out;
  int frames = 100;
  // Cameras: 1-3; camera 2 and 3 look at the working volume from 45 degrees left and right.
  int cameras = 1;
  // With 2-3 cameras, keep the hand's position where every camera sees it (its root projects well
  // inside each image, in front of each camera), as a capture rig is set up (so no pose is placed
  // partly out of view then); false: camera 1's view only, the others see the hand when they happen to.
  bool hand_in_every_view = true;
  std::uint64_t seed = 1;
  // Smooth motion (for fitting) instead of independent poses (for training).
  bool sequence = false;
  // The hand mask ends this far (mm) past the wrist crease, towards the elbow. NYU's wrist keypoints
  // (PALM_1, PALM_2) lie only 1-10 mm on the hand's side of the crease, so a forest trained on masks
  // that end exactly there is unsure at them; the paper's painted masks include part of the wrist.
  double wrist_margin_mm = 0;
  // Intrinsics of every camera (NYU/PrimeSense by default).
  CameraIntrinsics camera;
  // Users shown: frame f (0-based) belongs to user f * users / frames. Training sets want many (the
  // forest and the ConvNet must generalise across hands), a fitting sequence usually one.
  int users = 1;
  UserShapeOptions user_shape;
  // The hand shown: the model's own side, or its mirror image with every pose mirrored (a left hand
  // from a right-hand model, NYU's right-hand poses becoming a left hand's).
  HandSide side = HandSide::kRight;
  // Hands shown: 1, or 2 (the paper's two hands apart): a second hand, the other side's, of the next
  // user (users wrap around; with one user, the same person's other hand), with poses of its own (the
  // same generator on a stream of its own, mirrored), its own arm and body. Both hands' roots are kept
  // on their own side of the camera's x = 0 plane, at least min_hand_gap_mm apart in x (hand 1 on
  // the side a right hand's poses keep: x < 0 for a right hand), so they do not touch; its truth is in
  // joint_data_hand2.mat and coefficients_hand2.txt. At 120 mm the fingers of the two came within a
  // few centimetres and the tracker's hands apart no longer held; 250 keeps them apart (docs/results.md,
  // "Left and two hands").
  int hands = 1;
  double min_hand_gap_mm = 250;
  // With two hands, the second leaves the view once in each user's block of frames and comes back:
  // over this share of the block (independent poses: this share of the frames) its root eases out
  // sideways, away from the first hand, until it is out of view, and back. Its truth is kept (out of
  // the image), so a tracker's lost frames count as such. In [0, 1).
  double second_hand_away_share = 0.15;
  // With two hands, 0 draws both; 1 or 2 draws that hand alone (with its arm and body), the other's
  // truth still written: the same motion as a one-hand set, to measure what the second hand costs.
  int shown_hand = 0;
  PoseGeneratorOptions poses;
  SceneOptions scene;
  SensorModelOptions sensor;
  // Also write rgb_<k>_<f>.png: the scene with the hand painted red (render_color_frame.h), for
  // label making from colour.
  bool color = false;
  ColorFrameOptions color_frame;
  // Render frames SynthShardFrames(frames, shard, shards) only (1-based shard of `shards`), and no
  // summary files unless shards is 1.
  int shard = 1;
  int shards = 1;
  // Render nothing: check the frames of all `shards` shards and write the summary files (synth
  // --merge-shards).
  bool merge_shards = false;

  SynthOptions();
  void Check() const;
};

struct SynthReport {
  int frames = 0;
  int cameras = 0;
  int frames_written = 0;   // the others were already there (resume)
  std::vector<SynthUser> users;
  double mean_hand_pixels = 0;  // per frame and camera, after the sensor model; kept frames count too
  bool complete = false;        // every frame is there and the summary files are written
};

// The frames [first, end) (0-based) of shard k (1-based) of n: contiguous blocks of near-equal size.
struct FrameRange {
  int first = 0;
  int end = 0;
};
FrameRange SynthShardFrames(int frames, int shard, int shards);

// The user of frame f (0-based) in a dataset of `frames` frames and `users` users.
int SynthUserOfFrame(int frame, int frames, int users);

SynthReport SynthesizeDataset(const HandModel& model, const SynthOptions& options, const ProgressCallback& progress = {});

// Where synthetic camera k (1-based) sits relative to camera 1: rotated about a vertical axis through
// a point `distance_mm` in front of camera 1, by 0, -45 or +45 degrees.
Camera SynthCamera(const CameraIntrinsics& intrinsics, int k, double distance_mm = 700);

}  // namespace handpose
