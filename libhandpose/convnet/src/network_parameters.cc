#include "handpose/convnet/network_parameters.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/random.h"

namespace handpose {

std::vector<ParameterInfo> DescribeParameters(const NetworkArchitecture& arch) {
  arch.Check();
  std::vector<ParameterInfo> infos;
  for (std::size_t b = 0; b < arch.banks.size(); ++b) {
    int channels = 1;
    for (std::size_t s = 0; s < arch.banks[b].stages.size(); ++s) {
      const ConvStage& stage = arch.banks[b].stages[s];
      const std::string prefix = "bank" + std::to_string(b) + ".conv" + std::to_string(s);
      const std::int64_t fan_in = static_cast<std::int64_t>(channels) * stage.filter_size * stage.filter_size;
      infos.push_back({prefix + ".weights", stage.feature_maps * fan_in, fan_in, false});
      infos.push_back({prefix + ".bias", stage.feature_maps, fan_in, true});
      channels = stage.feature_maps;
    }
  }
  std::int64_t inputs = arch.ConcatenatedSize();
  for (std::size_t l = 0; l < arch.fc_sizes.size(); ++l) {
    const std::string prefix = "fc" + std::to_string(l);
    infos.push_back({prefix + ".weights", arch.fc_sizes[l] * inputs, inputs, false});
    infos.push_back({prefix + ".bias", arch.fc_sizes[l], inputs, true});
    inputs = arch.fc_sizes[l];
  }
  // The head after the fully connected layers, so that a network without one keeps the paper's list.
  inputs = arch.has_head() ? arch.HeadInputChannels() : 0;
  for (std::size_t l = 0; l < arch.head_sizes.size(); ++l) {
    const std::string prefix = "head" + std::to_string(l);
    infos.push_back({prefix + ".weights", static_cast<std::int64_t>(arch.head_sizes[l]) * inputs, inputs, false});
    infos.push_back({prefix + ".bias", arch.head_sizes[l], inputs, true});
    inputs = arch.head_sizes[l];
  }
  return infos;
}

template <typename T>
std::int64_t NetworkParameters<T>::TotalSize() const {
  std::int64_t total = 0;
  for (const std::vector<T>& tensor : tensors) total += static_cast<std::int64_t>(tensor.size());
  return total;
}

template <typename T>
void NetworkParameters<T>::SetZero() {
  for (std::vector<T>& tensor : tensors) std::fill(tensor.begin(), tensor.end(), T(0));
}

template <typename T>
NetworkParameters<T> ZeroParameters(const NetworkArchitecture& arch) {
  NetworkParameters<T> parameters;
  for (const ParameterInfo& info : DescribeParameters(arch)) {
    parameters.tensors.emplace_back(static_cast<std::size_t>(info.size), T(0));
  }
  return parameters;
}

template <typename T>
NetworkParameters<T> InitializeParameters(const NetworkArchitecture& arch, std::uint64_t seed) {
  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  NetworkParameters<T> parameters = ZeroParameters<T>(arch);
  for (std::size_t t = 0; t < infos.size(); ++t) {
    Rng rng(seed, t);
    const double bound = 1.0 / std::sqrt(static_cast<double>(infos[t].fan_in));
    for (T& value : parameters.tensors[t]) value = static_cast<T>(rng.Uniform(-bound, bound));
  }
  return parameters;
}

template struct NetworkParameters<float>;
template struct NetworkParameters<double>;
template NetworkParameters<float> ZeroParameters<float>(const NetworkArchitecture&);
template NetworkParameters<double> ZeroParameters<double>(const NetworkArchitecture&);
template NetworkParameters<float> InitializeParameters<float>(const NetworkArchitecture&, std::uint64_t);
template NetworkParameters<double> InitializeParameters<double>(const NetworkArchitecture&, std::uint64_t);

}  // namespace handpose
