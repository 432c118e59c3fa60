// A tracker for a hand of either side, which decides per track whether it is a right or a left hand.
// A right-hand and a left-hand HandTracker (the model and its mirror image, mirror_hand_model.h) both
// track a track's first frames, and each side sums the image residual of its fits (the mean distance
// of the fitted keypoints to the heat maps' peaks) over its first `frames` frames with a whole hand
// (a hand the image's edge cuts off says little about its side): a hand of the wrong side cannot
// reach its keypoints (on nyu-heldout-sequence and its left-hand mirror the right side's fits lie
// nearer on 95-100 % of single frames; docs/results.md, "Left and two hands"). The side with the
// smaller sum keeps the track and alone tracks its later frames; until then each frame reports the
// side leading so far. A track ends after new_track_after_frames frames in a row without a hand, and
// the next hand is decided anew.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "handpose/model/hand_model.h"
#include "handpose/track/hand_tracker.h"

namespace handpose {

struct SideDecisionOptions {
  // Frames with a whole hand (its mask off the image's edge) a decision sums over. >= 1.
  int frames = 5;
  // A side that finds no pose in a frame where the other does scores this image residual (px). > 0.
  double no_pose_residual_px = 40;
  // Frames in a row without a hand after which the next hand is a new track, its side decided
  // anew. >= 1.
  int new_track_after_frames = 15;

  void Check() const;
};

class SideDecidingTracker {
 public:
  // model may be either side; the tracker makes the other. The forest, networks and camera as for
  // HandTracker; they must outlive the tracker.
  SideDecidingTracker(const DecisionForest& forest, std::span<const ConvNetModel* const> convnets,
                      const HandModel& model, const CameraIntrinsics& camera, const HandTrackerOptions& options = {},
                      const SideDecisionOptions& decision = {});

  // The frame as the current (or leading) side's tracker saw it; valid until the next call.
  const TrackedFrame& Track(const cv::Mat& depth, int frame);
  // The same with the keypoints given (HandTracker::TrackWithKeypoints).
  const TrackedFrame& TrackWithKeypoints(const cv::Mat& depth, int frame,
                                         const std::vector<KeypointObservation>& keypoints);
  // The same with the forest's P(hand) given (HandTracker::TrackWithProbability).
  const TrackedFrame& TrackWithProbability(const cv::Mat& depth, int frame, const SharedHandProbability& shared);

  // Whether this track's side is decided, and the side reported (the leading one while deciding).
  bool decided() const { return decided_; }
  HandSide side() const { return side_; }
  // The reported side's tracker (its scale and thickness) and model.
  const HandTracker& tracker() const { return *trackers_[Index(side_)]; }
  const HandModel& model() const { return *models_[Index(side_)]; }
  // The side to report while the track has shown only hands cut off by the image's edge (a tracker of
  // several hands gives the other side of a hand it follows: two hands seen together are mostly one
  // person's left and right); none: the side leading over those frames.
  void SetSideHint(std::optional<HandSide> side) { hint_ = side; }
  // The track id both sides' records carry (HandTracker::SetHandId).
  void SetHandId(int id);
  // Starts a new track: the next frames decide the side again.
  void ResetTemporalState();

 private:
  static int Index(HandSide side) { return side == HandSide::kRight ? 0 : 1; }
  const TrackedFrame& TrackFrame(const cv::Mat& depth, int frame, const std::vector<KeypointObservation>* given,
                                 const SharedHandProbability* shared);

  SideDecisionOptions decision_;
  std::array<std::unique_ptr<HandModel>, 2> models_;  // right, left
  std::array<std::unique_ptr<HandTracker>, 2> trackers_;
  bool decided_ = false;
  HandSide side_ = HandSide::kRight;
  std::array<double, 2> residual_sum_ = {0, 0};       // over the whole hands
  std::array<double, 2> edge_residual_sum_ = {0, 0};  // over every frame with a hand
  int decision_frames_ = 0;  // frames with a whole hand summed so far
  std::optional<HandSide> hint_;
  int frames_without_hand_ = 0;
};

}  // namespace handpose
