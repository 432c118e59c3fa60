#include "handpose/convnet/gemm.h"

#include <algorithm>
#include <vector>

#include <immintrin.h>

namespace handpose {
namespace {

constexpr std::int64_t kChunkColumns = 256;  // columns of C a task owns
constexpr std::int64_t kDepthBlock = 256;    // k per packed panel
constexpr std::int64_t kRowBlock = 128;      // rows of A per packed block

// Packs rows [i0, i0 + mc) x depth [p0, p0 + kc) of A into panels of mr rows: panel by panel, for
// each k the mr values (zero beyond the last row).
template <typename T>
void PackA(MatrixRef<T> a, std::int64_t i0, std::int64_t mc, std::int64_t p0, std::int64_t kc, int mr, T* out) {
  for (std::int64_t ir = 0; ir < mc; ir += mr) {
    const std::int64_t rows = std::min<std::int64_t>(mr, mc - ir);
    for (std::int64_t p = 0; p < kc; ++p) {
      const T* column = a.data + (p0 + p) * a.col_stride + (i0 + ir) * a.row_stride;
      std::int64_t i = 0;
      for (; i < rows; ++i) out[i] = column[i * a.row_stride];
      for (; i < mr; ++i) out[i] = T(0);
      out += mr;
    }
  }
}

// Packs depth [p0, p0 + kc) x columns [j0, j0 + nc) of B into panels of nr columns.
template <typename T>
void PackB(MatrixRef<T> b, std::int64_t p0, std::int64_t kc, std::int64_t j0, std::int64_t nc, int nr, T* out) {
  for (std::int64_t jr = 0; jr < nc; jr += nr) {
    const std::int64_t cols = std::min<std::int64_t>(nr, nc - jr);
    for (std::int64_t p = 0; p < kc; ++p) {
      const T* row = b.data + (p0 + p) * b.row_stride + (j0 + jr) * b.col_stride;
      std::int64_t j = 0;
      if (b.col_stride == 1) {
        for (; j < cols; ++j) out[j] = row[j];
      } else {
        for (; j < cols; ++j) out[j] = row[j * b.col_stride];
      }
      for (; j < nr; ++j) out[j] = T(0);
      out += nr;
    }
  }
}

// Portable micro-kernel: an MR x NR tile of C from packed panels.
template <typename T, int MR, int NR>
void KernelGeneric(std::int64_t kc, const T* a, const T* b, T* c, std::int64_t ldc, int mr, int nr, bool load_c) {
  T acc[MR][NR] = {};
  for (std::int64_t p = 0; p < kc; ++p) {
    for (int i = 0; i < MR; ++i) {
      const T ai = a[i];
      for (int j = 0; j < NR; ++j) acc[i][j] += ai * b[j];
    }
    a += MR;
    b += NR;
  }
  for (int i = 0; i < mr; ++i) {
    T* row = c + i * ldc;
    for (int j = 0; j < nr; ++j) row[j] = load_c ? row[j] + acc[i][j] : acc[i][j];
  }
}

constexpr int kAvxRows = 8;
constexpr int kAvxColumns = 32;

__attribute__((target("avx512f"))) void KernelAvx512(std::int64_t kc, const float* a, const float* b, float* c,
                                                     std::int64_t ldc, int mr, int nr, bool load_c) {
  __m512 acc[kAvxRows][2];
#pragma GCC unroll 8
  for (int i = 0; i < kAvxRows; ++i) acc[i][0] = acc[i][1] = _mm512_setzero_ps();
  for (std::int64_t p = 0; p < kc; ++p) {
    const __m512 b0 = _mm512_loadu_ps(b);
    const __m512 b1 = _mm512_loadu_ps(b + 16);
#pragma GCC unroll 8
    for (int i = 0; i < kAvxRows; ++i) {
      const __m512 ai = _mm512_set1_ps(a[i]);
      acc[i][0] = _mm512_fmadd_ps(ai, b0, acc[i][0]);
      acc[i][1] = _mm512_fmadd_ps(ai, b1, acc[i][1]);
    }
    a += kAvxRows;
    b += kAvxColumns;
  }
  const __mmask16 mask0 = static_cast<__mmask16>(nr >= 16 ? 0xFFFF : (1u << nr) - 1);
  const __mmask16 mask1 = static_cast<__mmask16>(nr >= 32 ? 0xFFFF : nr <= 16 ? 0 : (1u << (nr - 16)) - 1);
#pragma GCC unroll 8
  for (int i = 0; i < kAvxRows; ++i) {
    if (i >= mr) break;
    float* row = c + i * ldc;
    __m512 v0 = acc[i][0], v1 = acc[i][1];
    if (load_c) {
      v0 = _mm512_add_ps(v0, _mm512_maskz_loadu_ps(mask0, row));
      v1 = _mm512_add_ps(v1, _mm512_maskz_loadu_ps(mask1, row + 16));
    }
    _mm512_mask_storeu_ps(row, mask0, v0);
    _mm512_mask_storeu_ps(row + 16, mask1, v1);
  }
}

template <typename T>
using Kernel = void (*)(std::int64_t, const T*, const T*, T*, std::int64_t, int, int, bool);

template <typename T>
void GemmBlocked(std::int64_t m, std::int64_t n, std::int64_t k, MatrixRef<T> a, MatrixRef<T> b, bool accumulate, T* c,
                 std::int64_t ldc, const ParallelOptions& parallel, Kernel<T> kernel, int mr, int nr) {
  if (m <= 0 || n <= 0) return;
  if (k <= 0) {
    if (!accumulate) {
      for (std::int64_t i = 0; i < m; ++i) std::fill(c + i * ldc, c + i * ldc + n, T(0));
    }
    return;
  }
  const std::int64_t chunks = (n + kChunkColumns - 1) / kChunkColumns;
  ParallelOptions options = parallel;
  options.grain = 1;
  ParallelFor(
      0, chunks,
      [&](std::int64_t chunk_begin, std::int64_t chunk_end) {
        thread_local std::vector<T> packed_a, packed_b;
        const std::int64_t mc_max = std::min(kRowBlock, (m + mr - 1) / mr * mr);
        const std::int64_t kc_max = std::min(kDepthBlock, k);
        packed_a.resize(static_cast<std::size_t>(mc_max * kc_max));
        packed_b.resize(static_cast<std::size_t>(kChunkColumns * kc_max));
        for (std::int64_t chunk = chunk_begin; chunk < chunk_end; ++chunk) {
          const std::int64_t j0 = chunk * kChunkColumns;
          const std::int64_t nc = std::min(kChunkColumns, n - j0);
          for (std::int64_t p0 = 0; p0 < k; p0 += kDepthBlock) {
            const std::int64_t kc = std::min(kDepthBlock, k - p0);
            PackB(b, p0, kc, j0, nc, nr, packed_b.data());
            const bool load_c = accumulate || p0 > 0;
            for (std::int64_t i0 = 0; i0 < m; i0 += kRowBlock) {
              const std::int64_t mc = std::min(kRowBlock, m - i0);
              PackA(a, i0, mc, p0, kc, mr, packed_a.data());
              for (std::int64_t jr = 0; jr < nc; jr += nr) {
                const T* panel_b = packed_b.data() + (jr / nr) * nr * kc;
                for (std::int64_t ir = 0; ir < mc; ir += mr) {
                  kernel(kc, packed_a.data() + (ir / mr) * mr * kc, panel_b, c + (i0 + ir) * ldc + j0 + jr, ldc,
                         static_cast<int>(std::min<std::int64_t>(mr, mc - ir)),
                         static_cast<int>(std::min<std::int64_t>(nr, nc - jr)), load_c);
                }
              }
            }
          }
        }
      },
      options);
}

}  // namespace

bool GemmUsesAvx512() {
  static const bool supported = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                                __builtin_cpu_supports("avx512vl");
  return supported;
}

template <>
void Gemm<float>(std::int64_t m, std::int64_t n, std::int64_t k, MatrixRef<float> a, MatrixRef<float> b, bool accumulate,
                 float* c, std::int64_t ldc, const ParallelOptions& parallel) {
  if (GemmUsesAvx512()) {
    GemmBlocked<float>(m, n, k, a, b, accumulate, c, ldc, parallel, KernelAvx512, kAvxRows, kAvxColumns);
  } else {
    GemmBlocked<float>(m, n, k, a, b, accumulate, c, ldc, parallel, KernelGeneric<float, 4, 16>, 4, 16);
  }
}

template <>
void Gemm<double>(std::int64_t m, std::int64_t n, std::int64_t k, MatrixRef<double> a, MatrixRef<double> b,
                  bool accumulate, double* c, std::int64_t ldc, const ParallelOptions& parallel) {
  GemmBlocked<double>(m, n, k, a, b, accumulate, c, ldc, parallel, KernelGeneric<double, 4, 8>, 4, 8);
}

}  // namespace handpose
