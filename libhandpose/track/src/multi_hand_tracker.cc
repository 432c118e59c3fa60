#include "handpose/track/multi_hand_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "handpose/core/depth_image.h"
#include "handpose/core/error.h"
#include "handpose/core/parallel_for.h"
#include "handpose/model/mirror_hand_model.h"

namespace handpose {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The mean of a record's 14 keypoints (camera frame, mm).
Eigen::Vector3d KeypointCentre(const PoseRecord& record) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const PoseRecordKeypoint& keypoint : record.keypoints) sum += keypoint.xyz;
  return sum / static_cast<double>(std::max<std::size_t>(record.keypoints.size(), 1));
}

}  // namespace

void MultiHandOptions::Check() const {
  CheckInput(max_hands >= 1, "MultiHandOptions", "max_hands must be >= 1");
  decision.Check();
  CheckInput(end_after_frames >= 1, "MultiHandOptions", "end_after_frames must be >= 1");
  CheckInput(clear_margin_px >= 0, "MultiHandOptions", "clear_margin_px must be >= 0");
  CheckInput(std::isfinite(min_hand_distance_mm) && min_hand_distance_mm >= 0, "MultiHandOptions",
             "min_hand_distance_mm must be >= 0");
}

// A tracker, free (id 0) or following hand `id`.
struct MultiHandTracker::Slot {
  std::unique_ptr<HandModel> model;  // the fixed side's (with `one`)
  std::unique_ptr<HandTracker> one;
  std::unique_ptr<SideDecidingTracker> either;
  int id = 0;
  int missed = 0;                      // frames in a row without the hand
  Eigen::Vector3d center;              // where the hand last was (u, v in pixels, depth in mm)
  BlobRegion region;                   // where its mask may take blobs this frame
  cv::Mat probability, depth;          // the frame's P(hand) and depth with the other hands cleared
  cv::Mat grown_mask;                  // its hand's last mask, grown by clear_margin_px
  bool has_mask = false;
  const TrackedFrame* result = nullptr;

  const HandTracker& tracker() const { return one ? *one : either->tracker(); }
  void SetId(int track) {
    id = track;
    if (one) {
      one->SetHandId(std::max(track, 1));
    } else {
      either->SetHandId(std::max(track, 1));
    }
  }
  void Free() {
    SetId(0);
    missed = 0;
    has_mask = false;
    result = nullptr;
    // The shape estimate stays: a hand back after a short absence is most likely the one that
    // left, and the tracker starts a new estimate itself after new_user_after_frames without one.
    if (one) {
      one->ResetTemporalState();
    } else {
      either->ResetTemporalState();
    }
  }
};

MultiHandTracker::MultiHandTracker(const DecisionForest& forest, std::span<const ConvNetModel* const> convnets,
                                   const HandModel& model, const CameraIntrinsics& camera,
                                   const HandTrackerOptions& options, const MultiHandOptions& multi)
    : forest_(&forest), camera_(camera), options_(options), multi_(multi) {
  multi_.Check();
  options_.Check();
  camera_.Check();
  if (options_.forest_offsets_for_camera) options_.forest.offset_scale = ForestOffsetScale(camera_);
  const int side = 2 * multi_.clear_margin_px + 1;
  kernel_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(side, side));
  for (int i = 0; i < multi_.max_hands; ++i) {
    auto slot = std::make_unique<Slot>();
    if (multi_.side) {
      slot->model = std::make_unique<HandModel>(HandModelForSide(model, *multi_.side));
      slot->one = std::make_unique<HandTracker>(forest, convnets, *slot->model, camera_, options);
    } else {
      slot->either = std::make_unique<SideDecidingTracker>(forest, convnets, model, camera_, options, multi_.decision);
    }
    slots_.push_back(std::move(slot));
  }
  followed_.reserve(slots_.size());
  hands_.reserve(slots_.size());
}

MultiHandTracker::~MultiHandTracker() = default;

void MultiHandTracker::TrackSlot(Slot& slot, const cv::Mat& depth, int frame, const SharedHandProbability& shared) {
  slot.result = slot.one ? &slot.one->TrackWithProbability(depth, frame, shared)
                         : &slot.either->TrackWithProbability(depth, frame, shared);
}

const HandTracker& MultiHandTracker::TrackerOf(int id) const {
  for (const std::unique_ptr<Slot>& slot : slots_) {
    if (slot->id == id && id != 0) return slot->tracker();
  }
  throw Error("MultiHandTracker: no hand " + std::to_string(id) + " in the last frame");
}

const std::vector<TrackedHand>& MultiHandTracker::Track(const cv::Mat& depth, int frame) {
  CheckDepthImage(depth, "frame " + std::to_string(frame));
  CheckInput(depth.cols == camera_.width && depth.rows == camera_.height, "frame " + std::to_string(frame),
             "depth is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + ", the camera's is " +
                 std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
  Clock::time_point stage = Clock::now();
  forest_->HandProbability(depth, options_.forest, probability_);
  const double forest_ms = MillisecondsSince(stage);

  // The hands followed, one a thread, each on the blobs near where it last was, in a P(hand) cleared
  // where the other hands were in the last frame: neither the clean-up's fill nor its joining of
  // linked blobs may carry one hand's mask onto the other.
  std::vector<Slot*>& followed = followed_;
  followed.clear();
  for (const std::unique_ptr<Slot>& slot : slots_) {
    if (slot->id == 0) continue;
    slot->region.center = cv::Point2d(slot->center.x(), slot->center.y());
    slot->region.radius_px = options_.mask_region_mm * camera_.fx / slot->center.z();
    slot->region.strict = true;
    followed.push_back(slot.get());
  }
  for (Slot* slot : followed) {
    probability_.copyTo(slot->probability);
    depth.copyTo(slot->depth);
    for (const Slot* other : followed) {
      if (other == slot || !other->has_mask) continue;
      slot->probability.setTo(0, other->grown_mask);
      slot->depth.setTo(0, other->grown_mask);
    }
  }
  ParallelFor(
      0, static_cast<std::int64_t>(followed.size()),
      [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t i = begin; i < end; ++i) {
          Slot& slot = *followed[static_cast<std::size_t>(i)];
          TrackSlot(slot, slot.depth, frame, {&slot.probability, forest_ms, &slot.region});
        }
      },
      {0, 1});

  stage = Clock::now();
  const auto grow_mask = [&](Slot& slot) {
    slot.has_mask = slot.result->has_hand_center;
    if (slot.has_mask) cv::dilate(slot.result->mask, slot.grown_mask, kernel_);
  };
  for (Slot* slot : followed) grow_mask(*slot);
  // Two tracks on one hand (their fits' keypoint centres within min_hand_distance_mm): the younger
  // ends.
  const auto near = [&](const TrackedFrame& a, const TrackedFrame& b) {
    return a.hand_found && b.hand_found && (KeypointCentre(a.record) - KeypointCentre(b.record)).norm() <
                                               multi_.min_hand_distance_mm;
  };
  for (Slot* slot : followed) {
    for (const Slot* other : followed) {
      if (other->id != 0 && other->id < slot->id && near(*slot->result, *other->result)) {
        slot->Free();
        break;
      }
    }
  }
  std::erase_if(followed, [](const Slot* slot) { return slot->id == 0; });

  // A new hand, in what the followed ones leave, and not where one of them is.
  const auto free = std::find_if(slots_.begin(), slots_.end(), [](const auto& slot) { return slot->id == 0; });
  if (free != slots_.end()) {
    probability_.copyTo(cleared_);
    depth.copyTo(cleared_depth_);
    for (const Slot* slot : followed) {
      if (!slot->has_mask) continue;
      cleared_.setTo(0, slot->grown_mask);
      cleared_depth_.setTo(0, slot->grown_mask);
    }
    Slot& slot = **free;
    const double search_ms = MillisecondsSince(stage);
    slot.SetId(next_id_);  // its records carry the id it gets if it finds a hand
    if (slot.either) {
      // Beside a hand of a decided side, a new hand is most likely the other one.
      std::optional<HandSide> hint;
      for (const Slot* other : followed) {
        if (other->either->decided()) hint = OtherHandSide(other->either->side());
      }
      slot.either->SetSideHint(hint);
    }
    TrackSlot(slot, cleared_depth_, frame, {&cleared_, forest_ms, nullptr});
    const bool apart = std::none_of(followed.begin(), followed.end(), [&](const Slot* other) {
      const bool masks_near = other->result->has_hand_center && slot.result->has_hand_center &&
                              (UvdToXyz(camera_, slot.result->hand_center) - UvdToXyz(camera_, other->result->hand_center))
                                      .norm() < options_.mask_region_mm;
      return masks_near || near(*slot.result, *other->result);
    });
    if (slot.result->hand_found && apart) {
      ++next_id_;
      grow_mask(slot);
      followed.push_back(&slot);
    } else {
      slot.Free();
    }
    shared_ms_ = forest_ms + search_ms;
  } else {
    shared_ms_ = forest_ms;
  }

  // Each track goes on while its hand is seen, and ends after end_after_frames frames without it.
  hands_.clear();
  for (Slot* slot : followed) {
    if (slot->result->has_hand_center) slot->center = slot->result->hand_center;
    if (slot->result->hand_found) {
      slot->missed = 0;
      hands_.push_back({slot->id, slot->result});
    } else if (++slot->missed >= multi_.end_after_frames) {
      slot->Free();
    }
  }
  std::sort(hands_.begin(), hands_.end(), [](const TrackedHand& a, const TrackedHand& b) { return a.id < b.id; });
  return hands_;
}

}  // namespace handpose
