// The ConvNet's architecture as data (paper section 5, Fig. 5): a list of banks, one per level of the
// input pyramid, each a sequence of stages (valid convolution, ReLU, non-overlapping max pooling), whose
// outputs are flattened and concatenated into one vector that feeds fully connected layers; the last
// fully connected layer's outputs are the heat maps. Keeping this a description (with a JSON form that
// the model file stores) lets tests run a tiny network through the same code as the paper's, and lets
// experiments change sizes without touching code. Check() verifies that every size divides and that
// the last layer's size is heatmaps x heatmap_size^2.
//
// Beyond the paper, an optional convolutional head (head_sizes): per-pixel (1 x 1) convolutions over
// the banks' last feature maps stacked as channels (every bank must end at the same side S), ReLU
// between them, the last with one output per heat map; its S x S maps are upsampled bilinearly to
// heatmap_size and added to the fully connected output. The fully connected layers see the whole
// hand but learn every position separately; the head applies the same weights at every position, a
// translation-equivariant path for where, locally, a keypoint lies.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace handpose {

struct ConvStage {
  // Side of the square convolution filter, pixels (valid convolution: output = input - filter + 1).
  int filter_size = 5;
  // Output feature maps of the convolution.
  int feature_maps = 16;
  // Side of the non-overlapping max pooling window (1 = no pooling); it must divide the conv output.
  int pool_size = 2;
};

struct BankArchitecture {
  // Side of the square single-channel input image of this bank, pixels.
  int input_size = 96;
  // Convolution, ReLU, max pooling, in order.
  std::vector<ConvStage> stages;

  // Spatial side after stage `stage` (after its pooling); stage = -1 gives the input side.
  int SideAfterStage(int stage) const;
  // Side of the bank's output (after its last stage), and channels x side^2.
  int OutputSide() const { return SideAfterStage(static_cast<int>(stages.size()) - 1); }
  std::int64_t OutputSize() const;
  int OutputChannels() const { return stages.empty() ? 1 : stages.back().feature_maps; }
};

struct NetworkArchitecture {
  // One bank per pyramid level, finest first.
  std::vector<BankArchitecture> banks;
  // Outputs of each fully connected layer; ReLU follows every one but the last, whose outputs are the
  // heat maps (row-major, heat map after heat map).
  std::vector<int> fc_sizes;
  // Number of heat maps (keypoints) and their side in pixels.
  int heatmaps = 14;
  int heatmap_size = 18;
  // Outputs of each layer of the convolutional head (see above); empty: none (the paper). The last
  // must equal heatmaps.
  std::vector<int> head_sizes;

  // Length of the concatenated bank outputs (the first fully connected layer's input).
  std::int64_t ConcatenatedSize() const;
  std::int64_t OutputSize() const { return static_cast<std::int64_t>(heatmaps) * heatmap_size * heatmap_size; }
  bool has_head() const { return !head_sizes.empty(); }
  // The side S the banks end at, and their channels summed: the head's input (valid with a head).
  int HeadSide() const;
  int HeadInputChannels() const;
  // Throws handpose::Error naming the bank/stage/layer whose sizes do not work.
  void Check() const;

  nlohmann::json ToJson() const;
  static NetworkArchitecture FromJson(const nlohmann::json& json);
};

// An architecture JSON file (ToJson's form, docs/formats.md), checked; errors name the file.
NetworkArchitecture ReadNetworkArchitectureFile(const std::filesystem::path& path);

// The paper's network: banks for 96, 48 and 24 px, each 2 x (conv, ReLU, pool) with 16 then 32 maps
// (filters 5,6 / 5,5 / 4,4; pools 4,2 / 2,2 / 1,2), every bank ending at 32 x 9 x 9; concatenated 7,776
// -> FC 4,536 + ReLU -> FC 4,536 = 14 heat maps of 18 x 18.
NetworkArchitecture PaperArchitecture();
// A tiny network of the same shape (3 banks of 16, 8, 4 px, 2-4 maps, 3 heat maps of 4 x 4) for tests.
NetworkArchitecture SmallArchitecture();
// The keypoint refiner's network (keypoint_refiner.h; beyond the paper, after the cascade of Tompson et
// al. 2015): banks for 48 and 24 px (filters 5,5 / 5,2; pools 2,2 / 2,1), both ending at 32 x 9 x 9;
// concatenated 5,184 -> FC 1,024 + ReLU -> FC 2,016 = 14 heat maps of 12 x 12. An eighth of the
// paper's weights: it runs once a keypoint.
NetworkArchitecture KeypointRefinerArchitecture();
// The paper's network with a convolutional head of 128 then 14 outputs over its 96 x 9 x 9 bank
// outputs (14,222 parameters beside the fully connected layers' 56 M; beyond the paper).
NetworkArchitecture PaperWithHeadArchitecture();
// A tiny network with a head, for tests: banks of 16, 8 and 4 px all ending at 3 x 3, 3 heat maps of
// 6 x 6, head 5 -> 3.
NetworkArchitecture SmallWithHeadArchitecture();
// "paper", "paper-head", "small", "small-head" or "refiner"; anything else is an error.
NetworkArchitecture ArchitectureByName(const std::string& name);

}  // namespace handpose
