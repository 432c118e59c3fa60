#include "handpose/convnet/make_convnet_model.h"

#include <algorithm>

#include "handpose/core/error.h"

namespace handpose {

ConvNetModel MakeUntrainedConvNetModel(NetworkArchitecture architecture, int heatmaps) {
  CheckInput(heatmaps >= 1, "ConvNet model", "needs at least one heat map");
  CheckInput(!architecture.banks.empty() && !architecture.fc_sizes.empty(), "ConvNet model",
             "the architecture needs banks and fully connected layers");
  architecture.heatmaps = heatmaps;
  architecture.fc_sizes.back() = static_cast<int>(architecture.OutputSize());
  if (architecture.has_head()) architecture.head_sizes.back() = heatmaps;
  architecture.Check();
  ConvNetModel model;
  model.architecture = architecture;
  const int input = architecture.banks.front().input_size;
  for (std::size_t b = 0; b < architecture.banks.size(); ++b) {
    CheckInput(architecture.banks[b].input_size == input >> b, "ConvNet model",
               "bank " + std::to_string(b) + " must take " + std::to_string(input >> b) +
                   " px (each pyramid level halves the previous one)");
  }
  model.preprocessing.input_size = input;
  model.preprocessing.levels = static_cast<int>(architecture.banks.size());
  const int kernel = std::max(3, (9 * input / 96) | 1);
  model.preprocessing.lcn_kernel = kernel;
  model.preprocessing.lcn_sigma = kernel / 4.0;
  model.preprocessing.Check();
  return model;
}

}  // namespace handpose
