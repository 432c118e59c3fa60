// Bilinear upsampling of square maps, forward and its adjoint (backward), with PyTorch's
// F.interpolate(mode="bilinear", align_corners=False) sampling: output pixel o of an axis reads the
// input at (o + 0.5) * in / out - 0.5, clamped to >= 0, between its two nearest pixels. The
// convolutional head (conv_head.h) uses it to bring its S x S maps to the heat maps' side.
#pragma once

#include <algorithm>
#include <vector>

namespace handpose {

// The sampling of one axis: output pixel o blends input pixels first[o] and second[o] with weights
// 1 - weight[o] and weight[o].
struct BilinearAxis {
  BilinearAxis(int in_side, int out_side);
  int in_side = 0, out_side = 0;
  std::vector<int> first, second;
  std::vector<double> weight;
};

// out (out_side^2) += the upsampled in (in_side^2); row-major.
template <typename T>
void UpsampleBilinearAdd(const BilinearAxis& axis, const T* in, T* out) {
  for (int oy = 0; oy < axis.out_side; ++oy) {
    const T* row0 = in + axis.first[oy] * axis.in_side;
    const T* row1 = in + axis.second[oy] * axis.in_side;
    const T wy = static_cast<T>(axis.weight[oy]);
    T* out_row = out + oy * axis.out_side;
    for (int ox = 0; ox < axis.out_side; ++ox) {
      const int x0 = axis.first[ox], x1 = axis.second[ox];
      const T wx = static_cast<T>(axis.weight[ox]);
      const T top = (T(1) - wx) * row0[x0] + wx * row0[x1];
      const T bottom = (T(1) - wx) * row1[x0] + wx * row1[x1];
      out_row[ox] += (T(1) - wy) * top + wy * bottom;
    }
  }
}

// d_in (in_side^2, overwritten) = the adjoint of the upsampling applied to d_out (out_side^2).
template <typename T>
void UpsampleBilinearBackward(const BilinearAxis& axis, const T* d_out, T* d_in) {
  std::fill(d_in, d_in + axis.in_side * axis.in_side, T(0));
  for (int oy = 0; oy < axis.out_side; ++oy) {
    T* row0 = d_in + axis.first[oy] * axis.in_side;
    T* row1 = d_in + axis.second[oy] * axis.in_side;
    const T wy = static_cast<T>(axis.weight[oy]);
    const T* d_row = d_out + oy * axis.out_side;
    for (int ox = 0; ox < axis.out_side; ++ox) {
      const int x0 = axis.first[ox], x1 = axis.second[ox];
      const T wx = static_cast<T>(axis.weight[ox]);
      const T top = (T(1) - wy) * d_row[ox], bottom = wy * d_row[ox];
      row0[x0] += (T(1) - wx) * top;
      row0[x1] += wx * top;
      row1[x0] += (T(1) - wx) * bottom;
      row1[x1] += wx * bottom;
    }
  }
}

}  // namespace handpose
