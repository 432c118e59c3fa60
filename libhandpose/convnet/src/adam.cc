#include "handpose/convnet/adam.h"

#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "handpose/core/error.h"

namespace handpose {
namespace {

// The update's constants for one tensor at one step.
template <typename T>
struct AdamConstants {
  T decay, beta1, beta2, rate, inverse_root_correction2, epsilon;
};

// The update of elements [begin, end), one at a time. Raw restrict pointers: through the vectors'
// operator[] the compiler must assume the writes to m, v and w alias the reads and reload every
// pointer each element.
template <typename T>
void UpdateElements(std::int64_t begin, std::int64_t end, const AdamConstants<T>& c, const T* __restrict g,
                    T* __restrict m, T* __restrict v, T* __restrict w) {
  for (std::int64_t i = begin; i < end; ++i) {
    const T gradient = g[i] + c.decay * w[i];
    m[i] = c.beta1 * m[i] + (1 - c.beta1) * gradient;
    v[i] = c.beta2 * v[i] + (1 - c.beta2) * gradient * gradient;
    w[i] -= c.rate * m[i] / (std::sqrt(v[i]) * c.inverse_root_correction2 + c.epsilon);
  }
}

#if defined(__SSE2__)
// float: four at a time with SSE2 (the x86-64 baseline), the rest one at a time. Each lane does the
// scalar expression's operations in its order, and sqrtps and divps round exactly as sqrtss and divss
// do, so the bits are the scalar loop's (and do not depend on where a thread's block starts). The
// scalar loop spent a third of a training step of the paper's network here (sqrtss behind an errno
// check, one element a time; docs/results.md, "ConvNet").
void UpdateElements(std::int64_t begin, std::int64_t end, const AdamConstants<float>& c, const float* __restrict g,
                    float* __restrict m, float* __restrict v, float* __restrict w) {
  const __m128 decay = _mm_set1_ps(c.decay), beta1 = _mm_set1_ps(c.beta1), beta2 = _mm_set1_ps(c.beta2);
  const __m128 one_minus_beta1 = _mm_set1_ps(1 - c.beta1), one_minus_beta2 = _mm_set1_ps(1 - c.beta2);
  const __m128 rate = _mm_set1_ps(c.rate), root = _mm_set1_ps(c.inverse_root_correction2);
  const __m128 epsilon = _mm_set1_ps(c.epsilon);
  std::int64_t i = begin;
  for (; i + 4 <= end; i += 4) {
    const __m128 wi = _mm_loadu_ps(w + i);
    const __m128 gradient = _mm_add_ps(_mm_loadu_ps(g + i), _mm_mul_ps(decay, wi));
    const __m128 mi = _mm_add_ps(_mm_mul_ps(beta1, _mm_loadu_ps(m + i)), _mm_mul_ps(one_minus_beta1, gradient));
    const __m128 vi = _mm_add_ps(_mm_mul_ps(beta2, _mm_loadu_ps(v + i)),
                                 _mm_mul_ps(_mm_mul_ps(one_minus_beta2, gradient), gradient));
    const __m128 denominator = _mm_add_ps(_mm_mul_ps(_mm_sqrt_ps(vi), root), epsilon);
    _mm_storeu_ps(m + i, mi);
    _mm_storeu_ps(v + i, vi);
    _mm_storeu_ps(w + i, _mm_sub_ps(wi, _mm_div_ps(_mm_mul_ps(rate, mi), denominator)));
  }
  UpdateElements<float>(i, end, c, g, m, v, w);
}
#endif

}  // namespace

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
  AdamConstants<T> constants;
  constants.beta1 = static_cast<T>(options.beta1);
  constants.beta2 = static_cast<T>(options.beta2);
  constants.rate = static_cast<T>(options.learning_rate / correction1);
  constants.inverse_root_correction2 = static_cast<T>(1 / std::sqrt(correction2));
  constants.epsilon = static_cast<T>(options.epsilon);
  for (std::size_t t = 0; t < count; ++t) {
    std::vector<T>& w = parameters.tensors[t];
    const std::vector<T>& g = gradients.tensors[t];
    std::vector<T>& m = state.first_moment.tensors[t];
    std::vector<T>& v = state.second_moment.tensors[t];
    CheckInput(g.size() == w.size(), "Adam", "gradient of " + infos[t].name + " has the wrong size");
    if (m.size() != w.size()) m.assign(w.size(), T(0));
    if (v.size() != w.size()) v.assign(w.size(), T(0));
    constants.decay = infos[t].is_bias ? T(0) : static_cast<T>(options.weight_decay);
    ParallelOptions blocks = parallel;
    if (blocks.grain <= 0) blocks.grain = 1 << 16;
    ParallelFor(
        0, static_cast<std::int64_t>(w.size()),
        [&](std::int64_t begin, std::int64_t end) {
          UpdateElements(begin, end, constants, g.data(), m.data(), v.data(), w.data());
        },
        blocks);
  }
}

template void AdamStep<float>(const AdamOptions&, const std::vector<ParameterInfo>&, const NetworkParameters<float>&,
                              AdamState<float>&, NetworkParameters<float>&, const ParallelOptions&);
template void AdamStep<double>(const AdamOptions&, const std::vector<ParameterInfo>&, const NetworkParameters<double>&,
                               AdamState<double>&, NetworkParameters<double>&, const ParallelOptions&);

}  // namespace handpose
