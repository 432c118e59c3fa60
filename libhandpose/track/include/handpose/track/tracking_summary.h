// What a tracking run reports at its end (track --report): frames seen, frames with a pose, the frames
// without one and why, and for every stage of the pipeline the mean, median and 95th percentile of its
// time per frame (ms), from the timings of each frame's poses.jsonl record.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/ik/pose_record.h"

namespace handpose {

class TrackingSummary {
 public:
  void AddTracked(const PoseRecord& record);
  void AddMissing(int frame, const std::string& reason);

  int frames() const { return tracked_ + static_cast<int>(missing_.size()); }
  int tracked() const { return tracked_; }

  // {"frames", "tracked", "missing": [{"frame", "reason"}], "scale",
  //  "timings_ms": {stage: {"mean", "median", "p95"}}} with the stages in pipeline order.
  nlohmann::json ToJson(double scale) const;
  // Two lines for the terminal: frames and hands found, then the mean time of each stage.
  std::string Describe() const;

 private:
  int tracked_ = 0;
  std::vector<std::pair<int, std::string>> missing_;
  std::vector<std::string> stage_order_;
  std::map<std::string, std::vector<double>> stage_ms_;
};

}  // namespace handpose
