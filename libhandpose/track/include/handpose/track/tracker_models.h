// The three models a HandTracker runs with, loaded and owned together, so that a program linking
// libhandpose tracks with the shipped models in two lines:
//   const handpose::TrackerModels models = handpose::LoadTrackerModels();
//   handpose::HandTracker tracker(models.forest, models.convnet, models.hand, camera.intrinsics);
// Each path left empty is found by FindModelFile (core/find_model_file.h: HANDPOSE_MODEL_DIR, the
// installed share/handpose/models, the source tree's data/models) or, for the hand, is the default
// hand (model/hand_model.h).
#pragma once

#include <filesystem>
#include <string>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/forest/decision_forest.h"
#include "handpose/model/hand_model.h"

namespace handpose {

struct TrackerModelPaths {
  // Empty: the shipped forest.bin, convnet.bin and the default hand.
  std::string forest;
  std::string convnet;
  std::string hand;
};

struct TrackerModels {
  DecisionForest forest;
  ConvNetModel convnet;
  HandModel hand;
  // The files they came from.
  std::filesystem::path forest_path, convnet_path, hand_path;
};

// Throws Error naming the file (or where it looked) when a model is missing or damaged.
TrackerModels LoadTrackerModels(const TrackerModelPaths& paths = {});

}  // namespace handpose
