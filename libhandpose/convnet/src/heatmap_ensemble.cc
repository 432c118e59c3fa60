#include "handpose/convnet/heatmap_ensemble.h"

#include <algorithm>
#include <string>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// Throws when member m would not read the first member's inputs or give its kind of output.
void CheckMatchesFirst(const ConvNetModel& first, const ConvNetModel& member, std::size_t m) {
  const std::string what = "ensemble member " + std::to_string(m + 1);
  const NetworkArchitecture &a = first.architecture, &b = member.architecture;
  CheckInput(b.heatmaps == a.heatmaps && b.heatmap_size == a.heatmap_size, what,
             "outputs " + std::to_string(b.heatmaps) + " heat maps of " + std::to_string(b.heatmap_size) +
                 " px, member 1 " + std::to_string(a.heatmaps) + " of " + std::to_string(a.heatmap_size) + " px");
  CheckInput(member.preprocessing.ToJson() == first.preprocessing.ToJson(), what,
             "was trained on inputs preprocessed otherwise than member 1's (crop side, depth window, pyramid)");
  bool same_inputs = b.banks.size() == a.banks.size();
  for (std::size_t i = 0; same_inputs && i < a.banks.size(); ++i)
    same_inputs = b.banks[i].input_size == a.banks[i].input_size;
  CheckInput(same_inputs, what, "its banks read other input sides than member 1's");
}

}  // namespace

HeatmapEnsemble::HeatmapEnsemble(std::span<const ConvNetModel* const> members, const InferenceOptions& options) {
  CheckInput(!members.empty(), "HeatmapEnsemble", "no network given");
  for (std::size_t m = 0; m < members.size(); ++m) {
    CheckInput(members[m] != nullptr, "HeatmapEnsemble", "member " + std::to_string(m + 1) + " is null");
    CheckMatchesFirst(*members.front(), *members[m], m);
  }
  preprocessing_ = members.front()->preprocessing;
  engines_.reserve(members.size());
  for (const ConvNetModel* member : members) engines_.emplace_back(member->architecture, member->parameters, options);
  if (members.size() > 1) mean_.resize(static_cast<std::size_t>(architecture().OutputSize()));
}

std::span<const float> HeatmapEnsemble::Run(std::span<const float* const> inputs) {
  if (engines_.size() == 1) return engines_.front().Run(inputs);
  std::fill(mean_.begin(), mean_.end(), 0.0f);
  for (InferenceEngine& engine : engines_) {
    const std::span<const float> maps = engine.Run(inputs);
    for (std::size_t i = 0; i < mean_.size(); ++i) mean_[i] += maps[i];
  }
  const float scale = 1.0f / static_cast<float>(engines_.size());
  for (float& value : mean_) value *= scale;
  return mean_;
}

}  // namespace handpose
