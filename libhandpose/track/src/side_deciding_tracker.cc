#include "handpose/track/side_deciding_tracker.h"

#include <cmath>

#include <opencv2/core.hpp>

#include "handpose/core/error.h"
#include "handpose/model/mirror_hand_model.h"

namespace handpose {
namespace {

// Whether a mask (CV_8UC1, or empty) has a pixel on the image's outermost rows or columns.
bool TouchesEdge(const cv::Mat& mask) {
  if (mask.empty()) return false;
  const int w = mask.cols, h = mask.rows;
  return cv::countNonZero(mask.row(0)) > 0 || cv::countNonZero(mask.row(h - 1)) > 0 ||
         cv::countNonZero(mask.col(0)) > 0 || cv::countNonZero(mask.col(w - 1)) > 0;
}

}  // namespace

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
  edge_residual_sum_ = {0, 0};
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
    const double right_px = right.hand_found ? right.record.residual_px : decision_.no_pose_residual_px;
    const double left_px = left.hand_found ? left.record.residual_px : decision_.no_pose_residual_px;
    edge_residual_sum_[0] += right_px;
    edge_residual_sum_[1] += left_px;
    // A hand the image's edge cuts off says little about its side (its fits reach what is left of
    // it either way): such frames do not count towards the decision, and until a whole hand has
    // been seen the side reported is the one leading over them.
    if (TouchesEdge(right.mask) || TouchesEdge(left.mask)) {
      if (decision_frames_ == 0) {
        side_ = hint_ ? *hint_ : edge_residual_sum_[1] < edge_residual_sum_[0] ? HandSide::kLeft : HandSide::kRight;
      }
      return side_ == HandSide::kRight ? right : left;
    }
    residual_sum_[0] += right_px;
    residual_sum_[1] += left_px;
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
