// Batch-1 inference of a trained network, the real-time path (paper section 5: 5.6 ms on a GPU,
// 139 ms on their CPU). Everything a frame needs is allocated when the engine is built, so Run()
// allocates nothing. The banks' convolutions are im2col + Gemm split over columns on all cores; the
// fully connected layers, >75% of the arithmetic and all of the memory traffic at batch 1, are
// matrix-vector products streaming their weights once (matrix_vector.h), optionally stored as
// bfloat16 or int8 to halve or quarter that traffic (weight_precision.h; accuracy costs in
// docs/results.md, "ConvNet"); a convolutional head (conv_head.h) runs in fp32. Results do not depend
// on the thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "handpose/convnet/conv2d.h"
#include "handpose/convnet/conv_head.h"
#include "handpose/convnet/network_architecture.h"
#include "handpose/convnet/int8_rows.h"
#include "handpose/convnet/network_parameters.h"
#include "handpose/convnet/weight_precision.h"
#include "handpose/core/parallel_for.h"

namespace handpose {

struct InferenceOptions {
  // Storage of the fully connected weights (convolutions always run in fp32).
  WeightPrecision fc_precision = WeightPrecision::kFloat32;
  // Threads and grain of the parallel loops.
  ParallelOptions parallel;

  void Check() const;
};

class InferenceEngine {
 public:
  InferenceEngine(const NetworkArchitecture& arch, const NetworkParameters<float>& parameters,
                  const InferenceOptions& options = {});

  const NetworkArchitecture& architecture() const { return arch_; }

  // inputs[b]: one image of bank b's side (row-major). Returns the heat maps (OutputSize() values,
  // heat map after heat map), valid until the next call.
  std::span<const float> Run(std::span<const float* const> inputs);

 private:
  struct Stage {
    ConvShape shape;
    int pool = 1;
    std::vector<float> weights, bias, col, conv, pooled;
    std::vector<std::int32_t> argmax;
  };
  struct FcLayer {
    std::int64_t inputs = 0, outputs = 0;
    std::vector<float> weights, bias;
    std::vector<std::uint16_t> weights_bf16;
    Int8Rows weights_int8;
    std::vector<float> output;
  };

  NetworkArchitecture arch_;
  InferenceOptions options_;
  std::vector<std::vector<Stage>> banks_;
  std::vector<float> concat_;
  std::vector<FcLayer> fc_;
  std::vector<std::vector<float>> head_tensors_;  // the head's weights and biases, fp32
  std::unique_ptr<ConvHead<float>> head_;         // null: no head
};

}  // namespace handpose
