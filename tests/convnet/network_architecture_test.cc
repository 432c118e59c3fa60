#include "handpose/convnet/network_architecture.h"

#include <gtest/gtest.h>

#include <string>

#include "handpose/convnet/network_parameters.h"
#include "handpose/core/error.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

TEST(NetworkArchitecture, PaperBanksEndAt32x9x9AndFeed7776IntoTheHeatMaps) {
  const NetworkArchitecture arch = PaperArchitecture();
  ASSERT_NO_THROW(arch.Check());
  // 96-5+1=92, /4=23, 23-6+1=18, /2=9;  48-5+1=44, /2=22, 22-5+1=18, /2=9;  24-4+1=21, /1=21, 21-4+1=18, /2=9.
  EXPECT_EQ(arch.banks[0].SideAfterStage(0), 23);
  EXPECT_EQ(arch.banks[1].SideAfterStage(0), 22);
  EXPECT_EQ(arch.banks[2].SideAfterStage(0), 21);
  for (const BankArchitecture& bank : arch.banks) {
    EXPECT_EQ(bank.SideAfterStage(1), 9);
    EXPECT_EQ(bank.OutputSize(), 32 * 9 * 9);
  }
  EXPECT_EQ(arch.ConcatenatedSize(), 7776);
  EXPECT_EQ(arch.OutputSize(), 4536);
  // FC weights: 7776 x 4536 + 4536 x 4536 floats = 224 MB.
  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  ASSERT_EQ(infos.size(), 16u);
  EXPECT_EQ(infos[12].name, "fc0.weights");
  EXPECT_EQ(infos[12].size + infos[14].size, 7776LL * 4536 + 4536LL * 4536);
  EXPECT_EQ(infos[2].name, "bank0.conv1.weights");
  EXPECT_EQ(infos[2].size, 32 * 16 * 6 * 6);
}

TEST(NetworkArchitecture, RefinerBanksEndAt32x9x9AndFeedTwelvePixelMaps) {
  const NetworkArchitecture arch = ArchitectureByName("refiner");
  ASSERT_NO_THROW(arch.Check());
  // 48-5+1=44, /2=22, 22-5+1=18, /2=9;  24-5+1=20, /2=10, 10-2+1=9, /1=9.
  ASSERT_EQ(arch.banks.size(), 2u);
  EXPECT_EQ(arch.banks[0].input_size, 48);
  EXPECT_EQ(arch.banks[1].input_size, 24);
  for (const BankArchitecture& bank : arch.banks) EXPECT_EQ(bank.OutputSize(), 32 * 9 * 9);
  EXPECT_EQ(arch.ConcatenatedSize(), 5184);
  EXPECT_EQ(arch.OutputSize(), 14 * 12 * 12);
  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  ASSERT_EQ(infos.size(), 12u);
  EXPECT_EQ(infos[8].name, "fc0.weights");
  EXPECT_EQ(infos[8].size + infos[10].size, 5184LL * 1024 + 1024LL * 2016);
}

TEST(NetworkArchitecture, CheckNamesWhatIsWrong) {
  NetworkArchitecture arch = PaperArchitecture();
  arch.banks[1].stages[0].pool_size = 3;  // 44 is not a multiple of 3
  try {
    arch.Check();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bank 1 stage 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("44"), std::string::npos) << e.what();
  }
  arch = PaperArchitecture();
  arch.fc_sizes.back() = 4000;
  EXPECT_THROW(arch.Check(), Error);
  arch = PaperArchitecture();
  arch.banks[2].stages[1].filter_size = 30;
  EXPECT_THROW(arch.Check(), Error);
  arch = PaperArchitecture();
  arch.banks.clear();
  EXPECT_THROW(arch.Check(), Error);
  EXPECT_THROW(ArchitectureByName("huge"), Error);
}

TEST(NetworkArchitecture, HeadNeedsBanksOfOneSideAndOneOutputAHeatMap) {
  const NetworkArchitecture paper_head = ArchitectureByName("paper-head");
  EXPECT_EQ(paper_head.HeadSide(), 9);
  EXPECT_EQ(paper_head.HeadInputChannels(), 96);
  EXPECT_EQ(DescribeParameters(paper_head).size(), DescribeParameters(PaperArchitecture()).size() + 4);
  EXPECT_EQ(DescribeParameters(paper_head).back().size, 14);
  auto expect_error = [](const NetworkArchitecture& arch, const std::string& part) {
    try {
      arch.Check();
      ADD_FAILURE() << "expected an error with " << part;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  NetworkArchitecture arch = SmallArchitecture();  // its banks end at 3, 2 and 1
  arch.head_sizes = {3};
  expect_error(arch, "bank 1 at 2");
  arch = SmallWithHeadArchitecture();
  arch.head_sizes = {5, 4};
  expect_error(arch, "4 outputs but there are 3 heat maps");
  arch = SmallWithHeadArchitecture();
  arch.head_sizes = {0, 3};
  expect_error(arch, "head layer 0");
  arch = SmallWithHeadArchitecture();
  arch.heatmap_size = 2;
  arch.fc_sizes.back() = 3 * 2 * 2;
  expect_error(arch, "under the banks' side 3");
}

TEST(NetworkArchitecture, JsonRoundTripAndBadJson) {
  for (const NetworkArchitecture& arch : {PaperArchitecture(), SmallArchitecture(), SmallWithHeadArchitecture()}) {
    const nlohmann::json json = arch.ToJson();
    EXPECT_EQ(NetworkArchitecture::FromJson(json).ToJson(), json);
    EXPECT_EQ(NetworkArchitecture::FromJson(json).head_sizes, arch.head_sizes);
  }
  EXPECT_FALSE(PaperArchitecture().ToJson().contains("head"));  // files from before heads read the same
  nlohmann::json json = SmallArchitecture().ToJson();
  json["banks"][0]["stages"][0].erase("pool");
  EXPECT_THROW(NetworkArchitecture::FromJson(json), Error);
  json = SmallArchitecture().ToJson();
  json["fc"] = {20, 47};
  EXPECT_THROW(NetworkArchitecture::FromJson(json), Error);
  // Sizes that are not integers of int's range are refused, not converted (a fuzz finding: 5.6e35).
  const auto message = [](const nlohmann::json& bad) {
    try {
      NetworkArchitecture::FromJson(bad);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  json = SmallArchitecture().ToJson();
  json["banks"][0]["input"] = 5.6e35;
  EXPECT_EQ(message(json), "ConvNet architecture JSON: 'input' must hold integers within int's range");
  json["banks"][0]["input"] = 16.5;
  EXPECT_EQ(message(json), "ConvNet architecture JSON: 'input' must hold integers within int's range");
  json = SmallArchitecture().ToJson();
  json["fc"] = {20, 4294967344ULL};
  EXPECT_EQ(message(json), "ConvNet architecture JSON: 'fc' must hold integers within int's range");
  json["fc"] = 20;
  EXPECT_EQ(message(json), "ConvNet architecture JSON: 'fc' must be an array");
  json = SmallArchitecture().ToJson();
  json["heatmaps"] = -3000000000LL;
  EXPECT_EQ(message(json), "ConvNet architecture JSON: 'heatmaps' must hold integers within int's range");
}

// Every layer within its bounds can still add up to more weights than any memory holds: Check counts
// them before anything is allocated.
TEST(NetworkArchitecture, ArchitecturesOfOverAGigaWeightAreRefused) {
  NetworkArchitecture arch = SmallArchitecture();
  arch.fc_sizes = {1 << 20, 1 << 20, arch.fc_sizes.back()};
  try {
    arch.Check();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds over 2^30 weights"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(PaperArchitecture().Check());
}

TEST(NetworkArchitecture, FileErrorsNameTheFile) {
  testing::TempDir dir;
  testing::WriteBytes(dir / "small.json", SmallArchitecture().ToJson().dump());
  EXPECT_EQ(ReadNetworkArchitectureFile(dir / "small.json").ToJson(), SmallArchitecture().ToJson());
  nlohmann::json json = SmallArchitecture().ToJson();
  json["fc"] = {20, 47};
  testing::WriteBytes(dir / "mismatch.json", json.dump());
  testing::WriteBytes(dir / "cut.json", SmallArchitecture().ToJson().dump().substr(0, 30));
  for (const char* name : {"mismatch.json", "cut.json", "missing.json"}) {
    try {
      ReadNetworkArchitectureFile(dir / name);
      ADD_FAILURE() << name << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
}

TEST(NetworkParameters, InitialisationIsSeededAndScaledByFanIn) {
  const NetworkArchitecture arch = SmallArchitecture();
  const auto a = InitializeParameters<float>(arch, 7);
  const auto b = InitializeParameters<float>(arch, 7);
  const auto c = InitializeParameters<float>(arch, 8);
  EXPECT_EQ(a.tensors, b.tensors);
  EXPECT_NE(a.tensors, c.tensors);
  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  for (std::size_t t = 0; t < infos.size(); ++t) {
    const float bound = 1.0f / std::sqrt(static_cast<float>(infos[t].fan_in));
    for (float v : a.tensors[t]) EXPECT_LE(std::abs(v), bound);
  }
}

}  // namespace
}  // namespace handpose
