// Several hands at once, as long as they do not touch (the paper's two-hand case, section 8). The
// forest runs once a frame; each hand track has a tracker of its own (HandTracker, or
// SideDecidingTracker when the side is decided per track) whose mask may only take the blobs within
// mask_region_mm of where its hand last was (a strict BlobRegion), so two tracks never share a blob
// and a track whose hand left the frame does not jump onto the other one. The tracks run one a
// thread. Then the forest's P(hand) is cleared under every tracked hand's mask and a free tracker
// looks for a new hand in what is left (the largest blob, as a one-hand tracker starts): it becomes a
// track with the next id. A track ends after end_after_frames frames in a row without its hand, and
// its id is not used again, so an id names one hand for as long as it is followed. Each followed
// hand's tracker sees P(hand) and the depth cleared where the other hands were in the last frame, so
// that the clean-up's fill and its joining of linked blobs do not grow one hand's mask onto the other
// and the network's crop, the depth look-up and the refinement see this hand alone; a new hand must
// lie mask_region_mm from every followed one and its fit min_hand_distance_mm from theirs, and of
// two tracks that end up on one hand the younger ends.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "handpose/model/hand_model.h"
#include "handpose/track/hand_tracker.h"
#include "handpose/track/side_deciding_tracker.h"

namespace handpose {

struct MultiHandOptions {
  // Hands tracked at most. >= 1.
  int max_hands = 2;
  // Every track's side, or none: decided per track (SideDecidingTracker with `decision`).
  std::optional<HandSide> side = HandSide::kRight;
  SideDecisionOptions decision;
  // Frames in a row without its hand after which a track ends. >= 1.
  int end_after_frames = 15;
  // P(hand) is cleared this far (pixels) around a tracked hand's mask before a new hand is looked
  // for, so that the rim the clean-up left out is not taken for another hand. >= 0.
  int clear_margin_px = 8;
  // Two hands apart have their keypoints' centres further apart than this (mm): a new hand nearer a
  // followed one, or found within mask_region_mm of it, is a part of it (a finger or the forearm cut
  // off from its mask), and of two tracks whose fits come this near the younger ends. >= 0.
  double min_hand_distance_mm = 80;

  void Check() const;
};

// One hand of a frame.
struct TrackedHand {
  // The track's id: 1 for the first hand seen, counting up, kept while the hand is followed.
  int id = 0;
  // The frame as the hand's tracker saw it (hand_found is true; record.side is its side), valid
  // until the next Track.
  const TrackedFrame* frame = nullptr;
};

class MultiHandTracker {
 public:
  // As HandTracker's; model is either side (the trackers of the other side get its mirror image).
  MultiHandTracker(const DecisionForest& forest, std::span<const ConvNetModel* const> convnets,
                   const HandModel& model, const CameraIntrinsics& camera, const HandTrackerOptions& options = {},
                   const MultiHandOptions& multi = {});
  ~MultiHandTracker();
  MultiHandTracker(const MultiHandTracker&) = delete;
  MultiHandTracker& operator=(const MultiHandTracker&) = delete;

  // The hands found in the frame, by id; valid until the next call.
  const std::vector<TrackedHand>& Track(const cv::Mat& depth, int frame);
  // The forest's and the new-hand search's time in the last frame (ms): what the hands share.
  double shared_ms() const { return shared_ms_; }
  // The tracker of a hand found in the last frame (its scale and thickness).
  const HandTracker& TrackerOf(int id) const;

 private:
  struct Slot;
  void TrackSlot(Slot& slot, const cv::Mat& depth, int frame, const SharedHandProbability& shared);

  const DecisionForest* forest_;
  CameraIntrinsics camera_;
  HandTrackerOptions options_;
  MultiHandOptions multi_;
  std::vector<std::unique_ptr<Slot>> slots_;  // max_hands trackers, free or following a hand
  int next_id_ = 1;
  cv::Mat probability_, cleared_, cleared_depth_;  // the frame's P(hand); it and the depth, the followed hands cleared
  cv::Mat kernel_;                 // clear_margin_px's disc
  std::vector<Slot*> followed_;  // this frame's followed hands (reused)
  std::vector<TrackedHand> hands_;
  double shared_ms_ = 0;
};

}  // namespace handpose
