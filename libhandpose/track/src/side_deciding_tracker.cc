#include "handpose/track/side_deciding_tracker.h"

#include <cmath>

#include "handpose/core/error.h"
#include "handpose/model/mirror_hand_model.h"

namespace handpose {

void SideDecisionOptions::Check() const {
  CheckInput(frames >= 1, "SideDecisionOptions", "frames must be >= 1");
  CheckInput(std::isfinite(no_pose_residual_px) && no_pose_residual_px > 0, "SideDecisionOptions",
             "no_pose_residual_px must be positive");
  CheckInput(new_track_after_frames >= 1, "SideDecisionOptions", "new_track_after_frames must be >= 1");
}

SideDecidingTracker::SideDecidingTracker(const DecisionForest& forest, std::span<const ConvNetModel* const> convnets,
                                         const HandModel& model, const CameraIntrinsics& camera,
                                         const HandTrackerOptions& options, const SideDecisionOptions& decision)
    : decision_(decision) {
  decision_.Check();
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    const int i = Index(side);
    models_[i] = std::make_unique<HandModel>(HandModelForSide(model, side));
    trackers_[i] = std::make_unique<HandTracker>(forest, convnets, *models_[i], camera, options);
  }
}

const TrackedFrame& SideDecidingTracker::Track(const cv::Mat& depth, int frame) {
  return TrackFrame(depth, frame, nullptr, nullptr);
}

const TrackedFrame& SideDecidingTracker::TrackWithProbability(const cv::Mat& depth, int frame,
                                                              const SharedHandProbability& shared) {
  return TrackFrame(depth, frame, nullptr, &shared);
}

const TrackedFrame& SideDecidingTracker::TrackWithKeypoints(const cv::Mat& depth, int frame,
                                                            const std::vector<KeypointObservation>& keypoints) {
  return TrackFrame(depth, frame, &keypoints, nullptr);
}

void SideDecidingTracker::SetHandId(int id) {
  for (const std::unique_ptr<HandTracker>& tracker : trackers_) tracker->SetHandId(id);
}

void SideDecidingTracker::ResetTemporalState() {
  for (const std::unique_ptr<HandTracker>& tracker : trackers_) tracker->ResetTemporalState();
  decided_ = false;
  residual_sum_ = {0, 0};
  decision_frames_ = 0;
  frames_without_hand_ = 0;
}

const TrackedFrame& SideDecidingTracker::TrackFrame(const cv::Mat& depth, int frame,
                                                    const std::vector<KeypointObservation>* given,
                                                    const SharedHandProbability* shared) {
  const auto track = [&](HandTracker& tracker) -> const TrackedFrame& {
    if (given) return tracker.TrackWithKeypoints(depth, frame, *given);
    return shared ? tracker.TrackWithProbability(depth, frame, *shared) : tracker.Track(depth, frame);
  };
  if (decided_) {
    const TrackedFrame& out = track(*trackers_[Index(side_)]);
    frames_without_hand_ = out.hand_found ? 0 : frames_without_hand_ + 1;
    if (frames_without_hand_ >= decision_.new_track_after_frames) ResetTemporalState();
    return out;
  }
  const TrackedFrame& right = track(*trackers_[0]);
  const TrackedFrame& left = track(*trackers_[1]);
  if (right.hand_found || left.hand_found) {
    frames_without_hand_ = 0;
    residual_sum_[0] += right.hand_found ? right.record.residual_px : decision_.no_pose_residual_px;
    residual_sum_[1] += left.hand_found ? left.record.residual_px : decision_.no_pose_residual_px;
    ++decision_frames_;
    side_ = residual_sum_[1] < residual_sum_[0] ? HandSide::kLeft : HandSide::kRight;
    if (decision_frames_ >= decision_.frames) {
      decided_ = true;
      trackers_[Index(OtherHandSide(side_))]->ResetTemporalState();
    }
  } else if (++frames_without_hand_ >= decision_.new_track_after_frames) {
    ResetTemporalState();
  }
  return side_ == HandSide::kRight ? right : left;
}

}  // namespace handpose
