#include "handpose/convnet/sgd_momentum.h"

#include "handpose/core/error.h"

namespace handpose {

void SgdOptions::Check() const {
  CheckInput(learning_rate > 0, "SgdOptions", "learning_rate must be > 0");
  CheckInput(momentum >= 0 && momentum < 1, "SgdOptions", "momentum must lie in [0, 1)");
  CheckInput(weight_decay >= 0, "SgdOptions", "weight_decay must be >= 0");
}

nlohmann::json SgdOptions::ToJson() const {
  return {{"learning_rate", learning_rate}, {"momentum", momentum}, {"weight_decay", weight_decay}};
}

template <typename T>
void SgdMomentumStep(const SgdOptions& options, const std::vector<ParameterInfo>& infos,
                     const NetworkParameters<T>& gradients, NetworkParameters<T>& velocity,
                     NetworkParameters<T>& parameters, const ParallelOptions& parallel) {
  options.Check();
  const std::size_t count = parameters.tensors.size();
  CheckInput(gradients.tensors.size() == count && infos.size() == count, "SGD",
             "gradients do not match the parameters");
  velocity.tensors.resize(count);
  for (std::size_t t = 0; t < count; ++t) {
    std::vector<T>& w = parameters.tensors[t];
    const std::vector<T>& g = gradients.tensors[t];
    std::vector<T>& v = velocity.tensors[t];
    CheckInput(g.size() == w.size(), "SGD", "gradient of " + infos[t].name + " has the wrong size");
    if (v.size() != w.size()) v.assign(w.size(), T(0));
    const T rate = static_cast<T>(options.learning_rate), momentum = static_cast<T>(options.momentum);
    const T decay = infos[t].is_bias ? T(0) : static_cast<T>(options.weight_decay);
    ParallelOptions blocks = parallel;
    if (blocks.grain <= 0) blocks.grain = 1 << 16;
    ParallelFor(
        0, static_cast<std::int64_t>(w.size()),
        [&](std::int64_t begin, std::int64_t end) {
          for (std::int64_t i = begin; i < end; ++i) {
            v[i] = momentum * v[i] - rate * (decay * w[i] + g[i]);
            w[i] += v[i];
          }
        },
        blocks);
  }
}

template void SgdMomentumStep<float>(const SgdOptions&, const std::vector<ParameterInfo>&,
                                     const NetworkParameters<float>&, NetworkParameters<float>&,
                                     NetworkParameters<float>&, const ParallelOptions&);
template void SgdMomentumStep<double>(const SgdOptions&, const std::vector<ParameterInfo>&,
                                      const NetworkParameters<double>&, NetworkParameters<double>&,
                                      NetworkParameters<double>&, const ParallelOptions&);

}  // namespace handpose
