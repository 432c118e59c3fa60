#include "handpose/track/multi_hand_tracker.h"

#include <algorithm>
#include <chrono>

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

}  // namespace

void MultiHandOptions::Check() const {
  CheckInput(max_hands >= 1, "MultiHandOptions", "max_hands must be >= 1");
  decision.Check();
  CheckInput(end_after_frames >= 1, "MultiHandOptions", "end_after_frames must be >= 1");
  CheckInput(clear_margin_px >= 0, "MultiHandOptions", "clear_margin_px must be >= 0");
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
    result = nullptr;
    if (one) {
      one->ResetTemporalState();
      one->RestartShapeEstimate();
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

  // The hands followed, one a thread, each on the blobs near where it last was.
  std::vector<Slot*> followed;
  for (const std::unique_ptr<Slot>& slot : slots_) {
    if (slot->id == 0) continue;
    slot->region.center = cv::Point2d(slot->center.x(), slot->center.y());
    slot->region.radius_px = options_.mask_region_mm * camera_.fx / slot->center.z();
    slot->region.strict = true;
    followed.push_back(slot.get());
  }
  ParallelFor(
      0, static_cast<std::int64_t>(followed.size()),
      [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t i = begin; i < end; ++i) {
          Slot& slot = *followed[static_cast<std::size_t>(i)];
          TrackSlot(slot, depth, frame, {&probability_, forest_ms, &slot.region});
        }
      },
      {0, 1});

  // A new hand, in what the followed ones leave.
  stage = Clock::now();
  const auto free = std::find_if(slots_.begin(), slots_.end(), [](const auto& slot) { return slot->id == 0; });
  if (free != slots_.end()) {
    probability_.copyTo(cleared_);
    const cv::Mat kernel =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * multi_.clear_margin_px + 1, 2 * multi_.clear_margin_px + 1));
    for (const Slot* slot : followed) {
      if (!slot->result->has_hand_center) continue;
      cv::dilate(slot->result->mask, dilated_, kernel);
      cleared_.setTo(0, dilated_);
    }
    Slot& slot = **free;
    const double search_ms = MillisecondsSince(stage);
    slot.SetId(next_id_);  // its records carry the id it gets if it finds a hand
    TrackSlot(slot, depth, frame, {&cleared_, forest_ms, nullptr});
    if (slot.result->hand_found) {
      ++next_id_;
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
