#include "handpose/track/tracker_models.h"

#include "handpose/core/find_model_file.h"

namespace handpose {

TrackerModels LoadTrackerModels(const TrackerModelPaths& paths) {
  const std::filesystem::path forest = FindModelFile(kDefaultForestFile, "forest", paths.forest);
  const std::filesystem::path convnet = FindModelFile(kDefaultConvNetFile, "ConvNet", paths.convnet);
  const std::filesystem::path hand = paths.hand.empty() ? DefaultHandModelPath() : std::filesystem::path(paths.hand);
  return TrackerModels{ReadForestFile(forest), ReadConvNetFile(convnet), LoadHandModel(hand), forest, convnet, hand};
}

}  // namespace handpose
