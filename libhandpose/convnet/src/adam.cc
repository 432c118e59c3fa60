#include "handpose/convnet/adam.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

void AdamOptions::Check() const {
  CheckInput(learning_rate > 0, "AdamOptions", "learning_rate must be > 0");
  CheckInput(beta1 >= 0 && beta1 < 1 && beta2 >= 0 && beta2 < 1, "AdamOptions", "beta1 and beta2 must lie in [0, 1)");
  CheckInput(epsilon > 0, "AdamOptions", "epsilon must be > 0");
  CheckInput(weight_decay >= 0, "AdamOptions", "weight_decay must be >= 0");
}

nlohmann::json AdamOptions::ToJson() const {
  return {{"learning_rate", learning_rate}, {"beta1", beta1}, {"beta2", beta2}, {"epsilon", epsilon},
          {"weight_decay", weight_decay}};
}

template <typename T>
void AdamStep(const AdamOptions& options, const std::vector<ParameterInfo>& infos, const NetworkParameters<T>& gradients,
              AdamState<T>& state, NetworkParameters<T>& parameters, const ParallelOptions& parallel) {
  options.Check();
  const std::size_t count = parameters.tensors.size();
  CheckInput(gradients.tensors.size() == count && infos.size() == count, "Adam", "gradients do not match the parameters");
  state.first_moment.tensors.resize(count);
  state.second_moment.tensors.resize(count);
  ++state.steps;
  // The bias corrections, folded into the step size and epsilon (in double: beta^t underflows late).
  const double correction1 = 1 - std::pow(options.beta1, static_cast<double>(state.steps));
  const double correction2 = 1 - std::pow(options.beta2, static_cast<double>(state.steps));
  const T beta1 = static_cast<T>(options.beta1), beta2 = static_cast<T>(options.beta2);
  const T rate = static_cast<T>(options.learning_rate / correction1);
  const T inverse_root_correction2 = static_cast<T>(1 / std::sqrt(correction2));
  const T epsilon = static_cast<T>(options.epsilon);
  for (std::size_t t = 0; t < count; ++t) {
    std::vector<T>& w = parameters.tensors[t];
    const std::vector<T>& g = gradients.tensors[t];
    std::vector<T>& m = state.first_moment.tensors[t];
    std::vector<T>& v = state.second_moment.tensors[t];
    CheckInput(g.size() == w.size(), "Adam", "gradient of " + infos[t].name + " has the wrong size");
    if (m.size() != w.size()) m.assign(w.size(), T(0));
    if (v.size() != w.size()) v.assign(w.size(), T(0));
    const T decay = infos[t].is_bias ? T(0) : static_cast<T>(options.weight_decay);
    ParallelOptions blocks = parallel;
    if (blocks.grain <= 0) blocks.grain = 1 << 16;
    ParallelFor(
        0, static_cast<std::int64_t>(w.size()),
        [&](std::int64_t begin, std::int64_t end) {
          for (std::int64_t i = begin; i < end; ++i) {
            const T gradient = g[i] + decay * w[i];
            m[i] = beta1 * m[i] + (1 - beta1) * gradient;
            v[i] = beta2 * v[i] + (1 - beta2) * gradient * gradient;
            w[i] -= rate * m[i] / (std::sqrt(v[i]) * inverse_root_correction2 + epsilon);
          }
        },
        blocks);
  }
}

template void AdamStep<float>(const AdamOptions&, const std::vector<ParameterInfo>&, const NetworkParameters<float>&,
                              AdamState<float>&, NetworkParameters<float>&, const ParallelOptions&);
template void AdamStep<double>(const AdamOptions&, const std::vector<ParameterInfo>&, const NetworkParameters<double>&,
                               AdamState<double>&, NetworkParameters<double>&, const ParallelOptions&);

}  // namespace handpose
