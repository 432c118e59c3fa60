#include "handpose/convnet/network_architecture.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/json_error_text.h"

namespace handpose {

int BankArchitecture::SideAfterStage(int stage) const {
  int side = input_size;
  for (int s = 0; s <= stage && s < static_cast<int>(stages.size()); ++s) {
    side = (side - stages[static_cast<std::size_t>(s)].filter_size + 1) / stages[static_cast<std::size_t>(s)].pool_size;
  }
  return side;
}

std::int64_t BankArchitecture::OutputSize() const {
  const std::int64_t side = OutputSide();
  return OutputChannels() * side * side;
}

std::int64_t NetworkArchitecture::ConcatenatedSize() const {
  std::int64_t size = 0;
  for (const BankArchitecture& bank : banks) size += bank.OutputSize();
  return size;
}

void NetworkArchitecture::Check() const {
  const std::string context = "ConvNet architecture";
  CheckInput(!banks.empty() && banks.size() <= 16, context, "needs 1 to 16 banks");
  for (std::size_t b = 0; b < banks.size(); ++b) {
    const BankArchitecture& bank = banks[b];
    const std::string where = context + ", bank " + std::to_string(b);
    CheckInput(bank.input_size >= 1 && bank.input_size <= 4096, where, "input_size must lie in [1, 4096]");
    CheckInput(!bank.stages.empty() && bank.stages.size() <= 16, where, "needs 1 to 16 stages");
    int side = bank.input_size;
    for (std::size_t s = 0; s < bank.stages.size(); ++s) {
      const ConvStage& stage = bank.stages[s];
      const std::string at = where + " stage " + std::to_string(s);
      CheckInput(stage.filter_size >= 1 && stage.filter_size <= side, at,
                 "filter_size " + std::to_string(stage.filter_size) + " must lie in [1, input side " +
                     std::to_string(side) + "]");
      CheckInput(stage.feature_maps >= 1 && stage.feature_maps <= 4096, at, "feature_maps must lie in [1, 4096]");
      const int conv = side - stage.filter_size + 1;
      CheckInput(stage.pool_size >= 1 && conv % stage.pool_size == 0, at,
                 "pool_size " + std::to_string(stage.pool_size) + " must divide the convolution output side " +
                     std::to_string(conv));
      side = conv / stage.pool_size;
    }
  }
  CheckInput(!fc_sizes.empty() && fc_sizes.size() <= 16, context, "needs 1 to 16 fully connected layers");
  for (std::size_t l = 0; l < fc_sizes.size(); ++l) {
    CheckInput(fc_sizes[l] >= 1 && fc_sizes[l] <= (1 << 20), context + ", fully connected layer " + std::to_string(l),
               "size must lie in [1, 2^20]");
  }
  // The weights, counted before anything is allocated for them: each bound above allows a network
  // far beyond any memory. kMaxParameters is 18 times the paper's 56 M.
  constexpr std::int64_t kMaxParameters = std::int64_t{1} << 30;
  std::int64_t parameters = 0;
  for (const BankArchitecture& bank : banks) {
    std::int64_t channels = 1;
    for (const ConvStage& stage : bank.stages) {
      parameters += (channels * stage.filter_size * stage.filter_size + 1) * stage.feature_maps;
      channels = stage.feature_maps;
    }
  }
  std::int64_t inputs = ConcatenatedSize();
  for (int size : fc_sizes) {
    parameters += (inputs + 1) * size;
    inputs = size;
    CheckInput(parameters <= kMaxParameters, context, "holds over 2^30 weights");
  }
  CheckInput(heatmaps >= 1 && heatmaps <= 4096 && heatmap_size >= 1 && heatmap_size <= 4096, context,
             "heatmaps and heatmap_size must lie in [1, 4096]");
  CheckInput(fc_sizes.back() == OutputSize(), context,
             "the last fully connected layer has " + std::to_string(fc_sizes.back()) + " outputs but " +
                 std::to_string(heatmaps) + " heat maps of " + std::to_string(heatmap_size) + "^2 need " +
                 std::to_string(OutputSize()));
  if (!has_head()) return;
  const int side = HeadSide();
  for (std::size_t b = 0; b < banks.size(); ++b) {
    const int bank_side = banks[b].OutputSide();
    CheckInput(bank_side == side, context + ", head",
               "every bank must end at the same side; bank 0 ends at " + std::to_string(side) + ", bank " +
                   std::to_string(b) + " at " + std::to_string(bank_side));
  }
  for (std::size_t l = 0; l < head_sizes.size(); ++l) {
    CheckInput(head_sizes[l] >= 1 && head_sizes[l] <= 4096, context + ", head layer " + std::to_string(l),
               "size must lie in [1, 4096]");
  }
  CheckInput(head_sizes.back() == heatmaps, context + ", head",
             "the last layer has " + std::to_string(head_sizes.back()) + " outputs but there are " +
                 std::to_string(heatmaps) + " heat maps");
  CheckInput(heatmap_size >= side, context + ", head",
             "heatmap_size " + std::to_string(heatmap_size) + " is under the banks' side " + std::to_string(side) +
                 " (the head upsamples)");
}

int NetworkArchitecture::HeadSide() const {
  return banks.empty() ? 0 : banks.front().OutputSide();
}

int NetworkArchitecture::HeadInputChannels() const {
  int channels = 0;
  for (const BankArchitecture& bank : banks) channels += bank.OutputChannels();
  return channels;
}

nlohmann::json NetworkArchitecture::ToJson() const {
  nlohmann::json json_banks = nlohmann::json::array();
  for (const BankArchitecture& bank : banks) {
    nlohmann::json stages = nlohmann::json::array();
    for (const ConvStage& s : bank.stages) {
      stages.push_back({{"filter", s.filter_size}, {"maps", s.feature_maps}, {"pool", s.pool_size}});
    }
    json_banks.push_back({{"input", bank.input_size}, {"stages", stages}});
  }
  nlohmann::json json = {{"banks", json_banks}, {"fc", fc_sizes}, {"heatmaps", heatmaps}, {"heatmap_size", heatmap_size}};
  if (has_head()) json["head"] = head_sizes;  // absent in the paper's, as in files written before heads
  return json;
}

namespace {

// An integer field: JSON's get<int> would convert a float or a larger integer unchecked (undefined
// for one beyond int's range).
int IntegerField(const nlohmann::json& value, const char* name) {
  bool in_range = false;
  if (value.is_number_unsigned()) {
    in_range = value.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  } else if (value.is_number_integer()) {
    const std::int64_t integer = value.get<std::int64_t>();
    in_range = integer >= std::numeric_limits<int>::min() && integer <= std::numeric_limits<int>::max();
  }
  if (!in_range) throw Error(std::string("ConvNet architecture JSON: '") + name + "' must hold integers within int's range");
  return static_cast<int>(value.get<std::int64_t>());
}

std::vector<int> IntegerArray(const nlohmann::json& value, const char* name) {
  if (!value.is_array()) throw Error(std::string("ConvNet architecture JSON: '") + name + "' must be an array");
  std::vector<int> values;
  for (const nlohmann::json& entry : value) values.push_back(IntegerField(entry, name));
  return values;
}

}  // namespace

NetworkArchitecture NetworkArchitecture::FromJson(const nlohmann::json& json) {
  NetworkArchitecture arch;
  try {
    for (const nlohmann::json& b : json.at("banks")) {
      BankArchitecture bank;
      bank.input_size = IntegerField(b.at("input"), "input");
      for (const nlohmann::json& s : b.at("stages")) {
        bank.stages.push_back({IntegerField(s.at("filter"), "filter"), IntegerField(s.at("maps"), "maps"),
                               IntegerField(s.at("pool"), "pool")});
      }
      arch.banks.push_back(bank);
    }
    arch.fc_sizes = IntegerArray(json.at("fc"), "fc");
    arch.heatmaps = IntegerField(json.at("heatmaps"), "heatmaps");
    arch.heatmap_size = IntegerField(json.at("heatmap_size"), "heatmap_size");
    if (json.contains("head")) arch.head_sizes = IntegerArray(json.at("head"), "head");
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("ConvNet architecture JSON: ") + JsonErrorText(e));
  }
  arch.Check();
  return arch;
}

NetworkArchitecture PaperArchitecture() {
  NetworkArchitecture arch;
  arch.banks = {{96, {{5, 16, 4}, {6, 32, 2}}}, {48, {{5, 16, 2}, {5, 32, 2}}}, {24, {{4, 16, 1}, {4, 32, 2}}}};
  arch.fc_sizes = {4536, 4536};
  arch.heatmaps = 14;
  arch.heatmap_size = 18;
  return arch;
}

NetworkArchitecture SmallArchitecture() {
  NetworkArchitecture arch;
  // 16 -> 14 -> 7 -> 6 -> 3;  8 -> 6 -> 3 -> 2 -> 2 (no pool);  4 -> 3 -> 3 -> 2 -> 1.
  arch.banks = {{16, {{3, 2, 2}, {2, 3, 2}}}, {8, {{3, 2, 2}, {2, 3, 1}}}, {4, {{2, 2, 1}, {2, 4, 2}}}};
  arch.fc_sizes = {20, 48};
  arch.heatmaps = 3;
  arch.heatmap_size = 4;
  return arch;
}

NetworkArchitecture KeypointRefinerArchitecture() {
  NetworkArchitecture arch;
  // 48 -> 44 -> 22 -> 18 -> 9;  24 -> 20 -> 10 -> 9 -> 9 (no pool).
  arch.banks = {{48, {{5, 16, 2}, {5, 32, 2}}}, {24, {{5, 16, 2}, {2, 32, 1}}}};
  arch.fc_sizes = {1024, 14 * 12 * 12};
  arch.heatmaps = 14;
  arch.heatmap_size = 12;
  return arch;
}

NetworkArchitecture PaperWithHeadArchitecture() {
  NetworkArchitecture arch = PaperArchitecture();
  arch.head_sizes = {128, arch.heatmaps};
  return arch;
}

NetworkArchitecture SmallWithHeadArchitecture() {
  NetworkArchitecture arch;
  // 16 -> 14 -> 7 -> 6 -> 3;  8 -> 6 -> 3 (no pools);  4 -> 3 (no pool).
  arch.banks = {{16, {{3, 2, 2}, {2, 3, 2}}}, {8, {{3, 2, 1}, {4, 3, 1}}}, {4, {{2, 2, 1}}}};
  arch.fc_sizes = {20, 3 * 6 * 6};
  arch.heatmaps = 3;
  arch.heatmap_size = 6;
  arch.head_sizes = {5, 3};
  return arch;
}

NetworkArchitecture ReadNetworkArchitectureFile(const std::filesystem::path& path) {
  try {
    return NetworkArchitecture::FromJson(nlohmann::json::parse(ReadFileText(path)));
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("not an architecture JSON file: ") + JsonErrorText(e));
  } catch (const Error& e) {
    if (std::string(e.what()).find(path.string()) != std::string::npos) throw;
    ThrowFileError(path, e.what());
  }
}

NetworkArchitecture ArchitectureByName(const std::string& name) {
  if (name == "paper") return PaperArchitecture();
  if (name == "paper-head") return PaperWithHeadArchitecture();
  if (name == "small") return SmallArchitecture();
  if (name == "small-head") return SmallWithHeadArchitecture();
  if (name == "refiner") return KeypointRefinerArchitecture();
  throw Error("ConvNet architecture: unknown preset '" + name + "' (paper, paper-head, small, small-head, refiner)");
}

}  // namespace handpose
