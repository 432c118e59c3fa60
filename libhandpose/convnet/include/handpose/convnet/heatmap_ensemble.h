// Several trained networks that read the same crops, run one after the other on each input, their
// heat maps averaged. Networks trained apart (another seed, other data, another architecture) make
// partly independent mistakes, so the mean map tends to lie nearer the truth than either; where they
// disagree on a keypoint, the mean holds one lobe per opinion and the peak fit keeps the stronger.
// The paper runs one network; the ensemble is beyond it (its cost, one network pass per member, and
// its accuracy are in docs/results.md, "Tracking").
//
// Every member must see the same input: the same preprocessing (crop, depth window, pyramid) and the
// same bank input sides; and produce the same output: as many heat maps of the same side. The
// members may differ in everything else (fully connected sizes, a convolutional head). Like
// InferenceEngine, Run() allocates nothing.
#pragma once

#include <span>
#include <vector>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/convnet/inference_engine.h"

namespace handpose {

class HeatmapEnsemble {
 public:
  // members: at least one; their weights are copied into the engines, so the models need not outlive
  // the ensemble.
  // Throws Error naming the first member that does not match the first one.
  HeatmapEnsemble(std::span<const ConvNetModel* const> members, const InferenceOptions& options = {});

  // The first member's settings, which every member shares where it matters (see above).
  const NetworkArchitecture& architecture() const { return engines_.front().architecture(); }
  const PreprocessOptions& preprocessing() const { return preprocessing_; }
  int size() const { return static_cast<int>(engines_.size()); }

  // inputs[b]: one image of bank b's side. Returns the mean of the members' heat maps (one member:
  // its own), valid until the next call.
  std::span<const float> Run(std::span<const float* const> inputs);

 private:
  PreprocessOptions preprocessing_;
  std::vector<InferenceEngine> engines_;
  std::vector<float> mean_;
};

}  // namespace handpose
