#include "handpose/convnet/upsample_bilinear.h"

#include <algorithm>

#include "handpose/core/error.h"

namespace handpose {

BilinearAxis::BilinearAxis(int in, int out) : in_side(in), out_side(out) {
  CheckInput(in >= 1 && out >= 1, "BilinearAxis", "sides must be >= 1");
  first.resize(static_cast<std::size_t>(out));
  second.resize(first.size());
  weight.resize(first.size());
  const double step = static_cast<double>(in) / out;
  for (int o = 0; o < out; ++o) {
    const double source = std::max(0.0, (o + 0.5) * step - 0.5);
    const int low = std::min(static_cast<int>(source), in - 1);
    first[static_cast<std::size_t>(o)] = low;
    second[static_cast<std::size_t>(o)] = std::min(low + 1, in - 1);
    weight[static_cast<std::size_t>(o)] = source - low;
  }
}

}  // namespace handpose
