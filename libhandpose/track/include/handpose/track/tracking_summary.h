// What a tracking run reports at its end (track --report): frames seen, frames with a pose, the frames
// without one and why, and for every stage of the pipeline the mean, median and 95th percentile of its
// time per frame (ms), from the timings of each frame's poses.jsonl record; with depth agreements added
// (depth_agreement.h), how well the fitted model explains each frame's depth, per frame and on average.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/ik/pose_record.h"
#include "handpose/track/depth_agreement.h"

namespace handpose {

class TrackingSummary {
 public:
  void AddTracked(const PoseRecord& record);
  void AddMissing(int frame, const std::string& reason);
  // The depth agreement of a tracked frame; options and renderer (GL_RENDERER) are reported with them.
  void AddDepthAgreement(int frame, const DepthAgreement& agreement, const DepthAgreementOptions& options,
                         const std::string& renderer);

  int frames() const { return tracked_ + static_cast<int>(missing_.size()); }
  int tracked() const { return tracked_; }

  // {"frames", "tracked", "missing": [{"frame", "reason"}], "scale", "thickness_offset_mm" (the
  //  hand's shape the tracker ended with),
  //  "timings_ms": {stage: {"mean", "median", "p95"}}} with the stages in pipeline order; with
  //  agreements also "depth_agreement": {"tolerance_mm", "renderer", "frames", "mean": {...},
  //  "per_frame": [{"frame", ...DepthAgreement::ToJson}]}, the mean over the frames scored.
  nlohmann::json ToJson(double scale, double thickness_mm = 0) const;
  // Two lines for the terminal: frames and hands found, then the mean time of each stage; a third with
  // the mean depth agreement when there is one.
  std::string Describe() const;
  // The mean of the agreements added (all zero without any).
  DepthAgreement MeanDepthAgreement() const;

 private:
  int tracked_ = 0;
  std::vector<std::pair<int, std::string>> missing_;
  std::vector<std::string> stage_order_;
  std::map<std::string, std::vector<double>> stage_ms_;
  std::vector<std::pair<int, DepthAgreement>> agreements_;
  DepthAgreementOptions agreement_options_;
  std::string renderer_;
};

}  // namespace handpose
