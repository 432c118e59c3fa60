// An untrained model for an architecture and a number of keypoints, with the preprocessing that
// fits it: the network's last fully connected layer resized to `heatmaps` maps (so the `small`
// test architecture, made for 3, serves a 14-keypoint dataset too), the crop resampled to the first
// bank's side, one pyramid level a bank, and the local contrast normalisation kernel scaled with the
// input (9 px at the paper's 96, at least 3) so that small networks see the same filtering.
#pragma once

#include "handpose/convnet/convnet_model_file.h"

namespace handpose {

// The parameters are left empty (TrainConvNet initialises them from its seed). Throws Error if the
// resulting architecture does not check, or the banks' sides are not successive halvings.
ConvNetModel MakeUntrainedConvNetModel(NetworkArchitecture architecture, int heatmaps);

}  // namespace handpose
