#include "handpose/convnet/matrix_vector.h"

#include <algorithm>

#include <immintrin.h>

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
__attribute__((target("avx512f"))) inline __m512 Load16(const std::uint16_t* p) {
  const __m256i half = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  return _mm512_castsi512_ps(_mm512_maskz_slli_epi32(kAll, _mm512_maskz_cvtepu16_epi32(kAll, half), 16));
}
__attribute__((target("avx512f"))) inline __m512 MaskedLoad16(const float* p, __mmask16 mask) {
  return _mm512_maskz_loadu_ps(mask, p);
}
__attribute__((target("avx512f,avx512bw,avx512vl"))) inline __m512 MaskedLoad16(const std::uint16_t* p, __mmask16 mask) {
  const __m256i half = _mm256_maskz_loadu_epi16(mask, p);
  return _mm512_castsi512_ps(_mm512_maskz_slli_epi32(kAll, _mm512_maskz_cvtepu16_epi32(kAll, half), 16));
}

// Horizontal sum (not _mm512_reduce_add_ps, which trips GCC 12's -Wmaybe-uninitialized).
__attribute__((target("avx512f"))) inline float Sum16(__m512 v) {
  alignas(64) float lanes[16];
  _mm512_store_ps(lanes, v);
  float sum = 0;
  for (float lane : lanes) sum += lane;
  return sum;
}

template <typename W>
__attribute__((target("avx512f,avx512bw,avx512vl"))) void RowsAvx512(std::int64_t begin, std::int64_t end,
                                                                      std::int64_t cols, const W* weights,
                                                                      const float* x, float* y) {
  const std::int64_t full = cols / 16 * 16;
  const auto tail = static_cast<__mmask16>((1u << (cols - full)) - 1);
  std::int64_t r = begin;
  for (; r + 4 <= end; r += 4) {
    const W* w0 = weights + r * cols;
    const W* w1 = w0 + cols;
    const W* w2 = w1 + cols;
    const W* w3 = w2 + cols;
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
    const W* w0 = weights + r * cols;
    __m512 a0 = _mm512_setzero_ps();
    for (std::int64_t c = 0; c < full; c += 16) a0 = _mm512_fmadd_ps(Load16(w0 + c), _mm512_loadu_ps(x + c), a0);
    if (tail != 0) a0 = _mm512_fmadd_ps(MaskedLoad16(w0 + full, tail), _mm512_maskz_loadu_ps(tail, x + full), a0);
    y[r] = Sum16(a0);
  }
}

template <typename W>
void MatrixVectorImpl(std::int64_t rows, std::int64_t cols, const W* weights, const float* x, const float* bias,
                      bool relu, float* y, const ParallelOptions& parallel) {
  ParallelOptions blocks = parallel;
  blocks.grain = 1;
  const bool avx512 = GemmUsesAvx512();
  const std::int64_t tasks = (rows + kRowsPerTask - 1) / kRowsPerTask;
  ParallelFor(
      0, tasks,
      [&](std::int64_t task_begin, std::int64_t task_end) {
        const std::int64_t begin = task_begin * kRowsPerTask;
        const std::int64_t end = std::min(rows, task_end * kRowsPerTask);
        if (avx512) {
          RowsAvx512(begin, end, cols, weights, x, y);
        } else {
          RowsGeneric(begin, end, cols, weights, x, y);
        }
        for (std::int64_t r = begin; r < end; ++r) {
          const float value = y[r] + (bias != nullptr ? bias[r] : 0.0f);
          y[r] = relu && value < 0 ? 0.0f : value;
        }
      },
      blocks);
}

}  // namespace

void MatrixVector(std::int64_t rows, std::int64_t cols, const float* weights, const float* x, const float* bias,
                  bool relu, float* y, const ParallelOptions& parallel) {
  MatrixVectorImpl(rows, cols, weights, x, bias, relu, y, parallel);
}

void MatrixVector(std::int64_t rows, std::int64_t cols, const std::uint16_t* weights, const float* x, const float* bias,
                  bool relu, float* y, const ParallelOptions& parallel) {
  MatrixVectorImpl(rows, cols, weights, x, bias, relu, y, parallel);
}

}  // namespace handpose
