// The batch-1 engine (and an ensemble of engines) allocates nothing per frame: this file replaces the global operator new of the
// test program with one that counts calls (it only counts; every other test is unaffected).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "handpose/convnet/heatmap_ensemble.h"
#include "handpose/convnet/inference_engine.h"
#include "handpose/convnet/make_convnet_model.h"
#include "handpose/convnet/weight_precision.h"

namespace {
std::atomic<long> allocation_count{0};
}  // namespace

void* operator new(std::size_t size) {
  ++allocation_count;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// The nothrow forms too (std::stable_sort's buffer), so that every new a delete here frees is malloc's:
// under AddressSanitizer the forms left out would be its own, and their memory freed by free() here.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++allocation_count;
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace handpose {
namespace {

void ExpectRunAllocatesNothingAfterTheFirstFrames(const NetworkArchitecture& arch) {
  const NetworkParameters<float> parameters = InitializeParameters<float>(arch, 1);
  std::vector<std::vector<float>> inputs;
  std::vector<const float*> pointers;
  for (const BankArchitecture& bank : arch.banks) inputs.emplace_back(bank.input_size * bank.input_size, 0.25f);
  for (const auto& input : inputs) pointers.push_back(input.data());
  for (const WeightPrecision precision : kWeightPrecisions) {
    for (const int threads : {1, 2}) {
      InferenceEngine engine(arch, parameters,
                             {.fc_precision = precision, .parallel = {.num_threads = threads, .grain = 0}});
      for (int frame = 0; frame < 3; ++frame) engine.Run(pointers);  // per-thread scratch grows here
      const long before = allocation_count;
      for (int frame = 0; frame < 20; ++frame) engine.Run(pointers);
      EXPECT_EQ(allocation_count - before, 0) << "threads " << threads;
    }
  }
}

TEST(InferenceEngine, RunAllocatesNothingAfterTheFirstFrames) {
  ExpectRunAllocatesNothingAfterTheFirstFrames(SmallArchitecture());
}

TEST(InferenceEngine, RunWithAConvolutionalHeadAllocatesNothingAfterTheFirstFrames) {
  ExpectRunAllocatesNothingAfterTheFirstFrames(SmallWithHeadArchitecture());
}

TEST(HeatmapEnsemble, RunAllocatesNothingAfterTheFirstFrames) {
  ConvNetModel first = MakeUntrainedConvNetModel(SmallArchitecture(), 3), second = first;
  first.parameters = InitializeParameters<float>(first.architecture, 1);
  second.parameters = InitializeParameters<float>(second.architecture, 2);
  const ConvNetModel* const members[] = {&first, &second};
  HeatmapEnsemble ensemble(members, {.fc_precision = WeightPrecision::kBfloat16, .parallel = {.num_threads = 2, .grain = 0}});
  std::vector<std::vector<float>> inputs;
  std::vector<const float*> pointers;
  for (const BankArchitecture& bank : first.architecture.banks) inputs.emplace_back(bank.input_size * bank.input_size, 0.25f);
  for (const auto& input : inputs) pointers.push_back(input.data());
  for (int frame = 0; frame < 3; ++frame) ensemble.Run(pointers);
  const long before = allocation_count;
  for (int frame = 0; frame < 20; ++frame) ensemble.Run(pointers);
  EXPECT_EQ(allocation_count - before, 0);
}

}  // namespace
}  // namespace handpose
