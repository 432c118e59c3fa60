#include "handpose/convnet/heatmap_ensemble.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gradient_check.h"
#include "handpose/convnet/make_convnet_model.h"
#include "handpose/core/error.h"

namespace handpose {
namespace {

ConvNetModel Model(const NetworkArchitecture& arch, std::uint64_t seed) {
  ConvNetModel model = MakeUntrainedConvNetModel(arch, 14);
  model.parameters = InitializeParameters<float>(model.architecture, seed);
  return model;
}

// Another architecture with the same inputs and outputs as SmallArchitecture().
NetworkArchitecture WiderSmallArchitecture() {
  NetworkArchitecture arch = SmallArchitecture();
  arch.fc_sizes.front() = 32;
  return arch;
}

class HeatmapEnsembleTest : public ::testing::Test {
 protected:
  HeatmapEnsembleTest() {
    for (const BankArchitecture& bank : a_.architecture.banks) {
      const std::vector<double> values =
          testing::RandomVector(static_cast<std::size_t>(bank.input_size * bank.input_size), 60 + inputs_.size(), 0, 1);
      inputs_.emplace_back(values.begin(), values.end());
    }
    for (const std::vector<float>& input : inputs_) pointers_.push_back(input.data());
  }
  std::vector<float> RunAlone(const ConvNetModel& model) {
    InferenceEngine engine(model.architecture, model.parameters);
    const std::span<const float> maps = engine.Run(pointers_);
    return {maps.begin(), maps.end()};
  }

  const ConvNetModel a_ = Model(SmallArchitecture(), 3), b_ = Model(WiderSmallArchitecture(), 4);
  std::vector<std::vector<float>> inputs_;
  std::vector<const float*> pointers_;
};

TEST_F(HeatmapEnsembleTest, OneMemberGivesItsOwnHeatMaps) {
  const ConvNetModel* const members[] = {&a_};
  HeatmapEnsemble ensemble(members);
  EXPECT_EQ(ensemble.size(), 1);
  const std::span<const float> maps = ensemble.Run(pointers_);
  const std::vector<float> alone = RunAlone(a_);
  ASSERT_EQ(maps.size(), alone.size());
  for (std::size_t i = 0; i < alone.size(); ++i) EXPECT_EQ(maps[i], alone[i]) << i;
}

TEST_F(HeatmapEnsembleTest, MembersOfOtherArchitecturesGiveTheMeanOfTheirHeatMaps) {
  const ConvNetModel* const members[] = {&a_, &b_};
  HeatmapEnsemble ensemble(members);
  EXPECT_EQ(ensemble.size(), 2);
  EXPECT_EQ(ensemble.architecture().fc_sizes, a_.architecture.fc_sizes);  // the first member's
  const std::vector<float> first = RunAlone(a_), second = RunAlone(b_);
  for (int pass = 0; pass < 2; ++pass) {  // the mean is remade, not accumulated, on every call
    const std::span<const float> maps = ensemble.Run(pointers_);
    ASSERT_EQ(maps.size(), first.size());
    float largest_difference = 0;
    for (std::size_t i = 0; i < first.size(); ++i) {
      EXPECT_NEAR(maps[i], 0.5f * (first[i] + second[i]), 1e-6f) << i;
      largest_difference = std::max(largest_difference, std::abs(first[i] - second[i]));
    }
    EXPECT_GT(largest_difference, 1e-3f);  // the members differ, so the mean is neither of them
  }
}

TEST_F(HeatmapEnsembleTest, RejectsMembersThatDoNotReadTheSameInputsOrGiveTheSameOutputs) {
  const auto error_of = [](std::span<const ConvNetModel* const> members) -> std::string {
    try {
      HeatmapEnsemble ensemble(members);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of({}).find("no network"), std::string::npos);
  const ConvNetModel other_maps = Model(SmallWithHeadArchitecture(), 5);  // 6 x 6 heat maps, not 4 x 4
  ConvNetModel other_crop = b_;
  other_crop.preprocessing.crop_side_mm = 250;
  ConvNetModel other_banks = b_;  // (only checked, never run)
  other_banks.architecture.banks.pop_back();
  for (const auto& [member, why] : {std::pair<const ConvNetModel*, std::string>{&other_maps, "heat maps"},
                                    {&other_crop, "preprocessed otherwise"},
                                    {&other_banks, "other input sides"}}) {
    const ConvNetModel* const members[] = {&a_, member};
    const std::string message = error_of(members);
    EXPECT_NE(message.find("ensemble member 2"), std::string::npos) << message;
    EXPECT_NE(message.find(why), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace handpose
