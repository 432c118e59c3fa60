#include "handpose/convnet/matrix_vector.h"

#include <immintrin.h>

#include <algorithm>
#include <type_traits>
#include <vector>

#include "handpose/convnet/bfloat16.h"
#include "handpose/convnet/gemm.h"

namespace handpose {
namespace {

constexpr std::int64_t kRowsPerTask = 64;

// The masked forms with a full mask: the unmasked intrinsics trip GCC 12's -Wmaybe-uninitialized
// (GCC bug 105593).
constexpr __mmask16 kAll = 0xFFFF;

inline float Widen(float w) { return w; }
inline float Widen(std::uint16_t w) { return Bfloat16ToFloat(w); }
inline float Widen(std::int8_t w) { return static_cast<float>(w); }

template <typename W>
void RowsGeneric(std::int64_t begin, std::int64_t end, std::int64_t cols, const W* weights, const float* x, float* y) {
  for (std::int64_t r = begin; r < end; ++r) {
    const W* row = weights + r * cols;
    float sum = 0;
    for (std::int64_t c = 0; c < cols; ++c) sum += Widen(row[c]) * x[c];
    y[r] = sum;
  }
}

__attribute__((target("avx512f"))) inline __m512 Load16(const float* p) { return _mm512_loadu_ps(p); }
__attribute__((target("avx512f"))) inline __m512 MaskedLoad16(const float* p, __mmask16 mask) {
  return _mm512_maskz_loadu_ps(mask, p);
}

// Horizontal sum (not _mm512_reduce_add_ps, which trips GCC 12's -Wmaybe-uninitialized).
__attribute__((target("avx512f"))) inline float Sum16(__m512 v) {
  alignas(64) float lanes[16];
  _mm512_store_ps(lanes, v);
  float sum = 0;
  for (float lane : lanes) sum += lane;
  return sum;
}

// fp32 rows, four at a time against the same x vector.
__attribute__((target("avx512f"))) void RowsAvx512(std::int64_t begin, std::int64_t end, std::int64_t cols,
                                                   const float* weights, const float* x, float* y) {
  const std::int64_t full = cols / 16 * 16;
  const auto tail = static_cast<__mmask16>((1u << (cols - full)) - 1);
  std::int64_t r = begin;
  for (; r + 4 <= end; r += 4) {
    const float* w0 = weights + r * cols;
    const float* w1 = w0 + cols;
    const float* w2 = w1 + cols;
    const float* w3 = w2 + cols;
    __m512 a0 = _mm512_setzero_ps(), a1 = _mm512_setzero_ps(), a2 = _mm512_setzero_ps(), a3 = _mm512_setzero_ps();
    for (std::int64_t c = 0; c < full; c += 16) {
      const __m512 xv = _mm512_loadu_ps(x + c);
      a0 = _mm512_fmadd_ps(Load16(w0 + c), xv, a0);
      a1 = _mm512_fmadd_ps(Load16(w1 + c), xv, a1);
      a2 = _mm512_fmadd_ps(Load16(w2 + c), xv, a2);
      a3 = _mm512_fmadd_ps(Load16(w3 + c), xv, a3);
    }
    if (tail != 0) {
      const __m512 xv = _mm512_maskz_loadu_ps(tail, x + full);
      a0 = _mm512_fmadd_ps(MaskedLoad16(w0 + full, tail), xv, a0);
      a1 = _mm512_fmadd_ps(MaskedLoad16(w1 + full, tail), xv, a1);
      a2 = _mm512_fmadd_ps(MaskedLoad16(w2 + full, tail), xv, a2);
      a3 = _mm512_fmadd_ps(MaskedLoad16(w3 + full, tail), xv, a3);
    }
    y[r] = Sum16(a0);
    y[r + 1] = Sum16(a1);
    y[r + 2] = Sum16(a2);
    y[r + 3] = Sum16(a3);
  }
  for (; r < end; ++r) {
    const float* w0 = weights + r * cols;
    __m512 a0 = _mm512_setzero_ps();
    for (std::int64_t c = 0; c < full; c += 16) a0 = _mm512_fmadd_ps(Load16(w0 + c), _mm512_loadu_ps(x + c), a0);
    if (tail != 0) a0 = _mm512_fmadd_ps(MaskedLoad16(w0 + full, tail), _mm512_maskz_loadu_ps(tail, x + full), a0);
    y[r] = Sum16(a0);
  }
}

// bfloat16 rows, 32 weights a step: one 64-byte load holds 16 pairs (even weight in the low half of
// each 32-bit word, odd in the high half); a shift and a mask turn them into two float vectors, which
// meet x's even and odd entries (deinterleaved once a call), so widening costs 2 instructions per 32
// weights instead of 4. Columns past the last multiple of 32 are summed one by one.
__attribute__((target("avx512f"))) void RowsAvx512Bf16(std::int64_t begin, std::int64_t end, std::int64_t cols,
                                                       const std::uint16_t* weights, const float* x,
                                                       const float* x_even, const float* x_odd, float* y) {
  constexpr int kRows = 4;  // rows streamed together: one stream per core cannot saturate memory
  const std::int64_t full = cols / 32 * 32;
  const __m512i high_half = _mm512_set1_epi32(static_cast<int>(0xFFFF0000u));
  for (std::int64_t r = begin; r < end; r += kRows) {
    const int rows = static_cast<int>(std::min<std::int64_t>(kRows, end - r));
    const std::uint16_t* row[kRows];
    for (int i = 0; i < kRows; ++i) row[i] = weights + (r + (i < rows ? i : 0)) * cols;
    __m512 even_sum[kRows], odd_sum[kRows];
    for (int i = 0; i < kRows; ++i) even_sum[i] = odd_sum[i] = _mm512_setzero_ps();
    for (std::int64_t c = 0; c < full; c += 32) {
      const __m512 xe = _mm512_loadu_ps(x_even + c / 2), xo = _mm512_loadu_ps(x_odd + c / 2);
#pragma GCC unroll 4
      for (int i = 0; i < kRows; ++i) {
        const __m512i pairs = _mm512_loadu_si512(row[i] + c);
        const __m512 even = _mm512_castsi512_ps(_mm512_maskz_slli_epi32(kAll, pairs, 16));
        const __m512 odd = _mm512_castsi512_ps(_mm512_and_si512(pairs, high_half));
        even_sum[i] = _mm512_fmadd_ps(even, xe, even_sum[i]);
        odd_sum[i] = _mm512_fmadd_ps(odd, xo, odd_sum[i]);
      }
    }
    for (int i = 0; i < rows; ++i) {
      float sum = Sum16(_mm512_add_ps(even_sum[i], odd_sum[i]));
      for (std::int64_t c = full; c < cols; ++c) sum += Bfloat16ToFloat(row[i][c]) * x[c];
      y[r + i] = sum;
    }
  }
}

// int8 rows, four at a time, 16 weights a step: each 16-byte load is sign-extended to 32 bits and
// converted to fp32 (2 instructions per 16 weights) to meet x; the row's scale is applied to the sum.
__attribute__((target("avx512f"))) void RowsAvx512Int8(std::int64_t begin, std::int64_t end, std::int64_t cols,
                                                       const std::int8_t* weights, const float* x, float* y) {
  constexpr int kRows = 4;
  const std::int64_t full = cols / 16 * 16;
  for (std::int64_t r = begin; r < end; r += kRows) {
    const int rows = static_cast<int>(std::min<std::int64_t>(kRows, end - r));
    const std::int8_t* row[kRows];
    for (int i = 0; i < kRows; ++i) row[i] = weights + (r + (i < rows ? i : 0)) * cols;
    __m512 sum[kRows];
    for (int i = 0; i < kRows; ++i) sum[i] = _mm512_setzero_ps();
    for (std::int64_t c = 0; c < full; c += 16) {
      const __m512 xv = _mm512_loadu_ps(x + c);
#pragma GCC unroll 4
      for (int i = 0; i < kRows; ++i) {
        const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row[i] + c));
        const __m512 w = _mm512_maskz_cvtepi32_ps(kAll, _mm512_maskz_cvtepi8_epi32(kAll, bytes));
        sum[i] = _mm512_fmadd_ps(w, xv, sum[i]);
      }
    }
    for (int i = 0; i < rows; ++i) {
      float total = Sum16(sum[i]);
      for (std::int64_t c = full; c < cols; ++c) total += static_cast<float>(row[i][c]) * x[c];
      y[r + i] = total;
    }
  }
}

// y = diag(row_scales) W x + bias (row_scales null: no scaling), then ReLU if asked.
template <typename W>
void MatrixVectorImpl(std::int64_t rows, std::int64_t cols, const W* weights, const float* row_scales, const float* x,
                      const float* bias, bool relu, float* y, const ParallelOptions& parallel) {
  ParallelOptions blocks = parallel;
  blocks.grain = 1;
  const bool avx512 = GemmUsesAvx512();
  const std::int64_t tasks = (rows + kRowsPerTask - 1) / kRowsPerTask;
  // x split into its even and odd entries for the bfloat16 kernel (reused across calls).
  thread_local std::vector<float> x_even, x_odd;
  if constexpr (std::is_same_v<W, std::uint16_t>) {
    if (avx512) {
      x_even.resize(static_cast<std::size_t>(cols / 2 + 1));
      x_odd.resize(x_even.size());
      for (std::int64_t c = 0; c + 1 < cols; c += 2) {
        x_even[static_cast<std::size_t>(c / 2)] = x[c];
        x_odd[static_cast<std::size_t>(c / 2)] = x[c + 1];
      }
    }
  }
  const float* even = x_even.data();
  const float* odd = x_odd.data();
  const auto body = [&](std::int64_t task_begin, std::int64_t task_end) {
    const std::int64_t begin = task_begin * kRowsPerTask;
    const std::int64_t end = std::min(rows, task_end * kRowsPerTask);
    if constexpr (std::is_same_v<W, std::uint16_t>) {
      if (avx512) RowsAvx512Bf16(begin, end, cols, weights, x, even, odd, y);
    } else if constexpr (std::is_same_v<W, std::int8_t>) {
      if (avx512) RowsAvx512Int8(begin, end, cols, weights, x, y);
    } else {
      if (avx512) RowsAvx512(begin, end, cols, weights, x, y);
    }
    if (!avx512) {
      RowsGeneric(begin, end, cols, weights, x, y);
    }
    for (std::int64_t r = begin; r < end; ++r) {
      const float scaled = row_scales != nullptr ? y[r] * row_scales[r] : y[r];
      const float value = scaled + (bias != nullptr ? bias[r] : 0.0f);
      y[r] = relu && value < 0 ? 0.0f : value;
    }
  };
  // A one-reference lambda: std::function holds it without allocating.
  ParallelFor(
      0, tasks, [&body](std::int64_t begin, std::int64_t end) { body(begin, end); }, blocks);
}

}  // namespace

void MatrixVector(std::int64_t rows, std::int64_t cols, const float* weights, const float* x, const float* bias,
                  bool relu, float* y, const ParallelOptions& parallel) {
  MatrixVectorImpl(rows, cols, weights, nullptr, x, bias, relu, y, parallel);
}

void MatrixVector(std::int64_t rows, std::int64_t cols, const std::uint16_t* weights, const float* x, const float* bias,
                  bool relu, float* y, const ParallelOptions& parallel) {
  MatrixVectorImpl(rows, cols, weights, nullptr, x, bias, relu, y, parallel);
}

void MatrixVector(const Int8Rows& weights, const float* x, const float* bias, bool relu, float* y,
                  const ParallelOptions& parallel) {
  MatrixVectorImpl(weights.rows, weights.cols, weights.values.data(), weights.scales.data(), x, bias, relu, y,
                   parallel);
}

}  // namespace handpose
