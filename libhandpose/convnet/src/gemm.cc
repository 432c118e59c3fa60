#include "handpose/convnet/gemm.h"

#include <immintrin.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace handpose {
namespace {

constexpr int kAvxRows = 8;  // the AVX-512 kernel's tile of C: 8 rows x 32 columns (2 vectors)
constexpr int kAvxColumns = 32;
constexpr std::int64_t kChunkColumns = 256;  // columns of C a task owns
constexpr std::int64_t kDepthBlock = 256;    // k per pass over a tile of C
constexpr std::int64_t kRowBlock = 128;      // rows of C a task owns
constexpr std::int64_t kPackRows = 64;       // from this many rows of C on, B is packed
constexpr std::int64_t kPackAColumns = 64;   // above this many columns of C, A is packed

// Where a micro-kernel reads its operands: A(i, p) at a[i * a_row + p * a_depth], B(p, j) at
// b[p * b_depth + j] (B's columns contiguous). A is read in place whatever its strides (one
// broadcast per value, so contiguity does not matter); B is read in place when its rows are
// contiguous, else packed into panels of kernel-width columns first.
template <typename T>
struct KernelOperands {
  const T* a;
  std::int64_t a_row, a_depth;
  const T* b;
  std::int64_t b_depth;
};

// Packs rows [i0, i0 + mc) x depth [p0, p0 + kc) of A into panels of mr rows: for each k the mr
// values of the panel side by side (zero beyond mc).
template <typename T>
void PackA(MatrixRef<T> a, std::int64_t i0, std::int64_t mc, std::int64_t p0, std::int64_t kc, int mr, T* out) {
  for (std::int64_t ir = 0; ir < mc; ir += mr) {
    const std::int64_t rows = std::min<std::int64_t>(mr, mc - ir);
    for (std::int64_t i = 0; i < rows; ++i) {
      const T* row = a.data + (i0 + ir + i) * a.row_stride + p0 * a.col_stride;
      for (std::int64_t p = 0; p < kc; ++p) out[p * mr + i] = row[p * a.col_stride];
    }
    for (std::int64_t i = rows; i < mr; ++i) {
      for (std::int64_t p = 0; p < kc; ++p) out[p * mr + i] = T(0);
    }
    out += mr * kc;
  }
}

// Packs depth [p0, p0 + kc) x columns [j0, j0 + nc) of B into panels of nr columns (zero beyond nc).
template <typename T>
void PackB(MatrixRef<T> b, std::int64_t p0, std::int64_t kc, std::int64_t j0, std::int64_t nc, int nr, T* out) {
  for (std::int64_t jr = 0; jr < nc; jr += nr) {
    const std::int64_t cols = std::min<std::int64_t>(nr, nc - jr);
    if (b.col_stride == 1) {
      for (std::int64_t p = 0; p < kc; ++p) {
        const T* row = b.data + (p0 + p) * b.row_stride + j0 + jr;
        T* target = out + p * nr;
        if (cols == kAvxColumns) {
          std::memcpy(target, row, kAvxColumns * sizeof(T));  // constant size: inlined vector moves
        } else {
          std::memcpy(target, row, static_cast<std::size_t>(cols) * sizeof(T));
        }
      }
    } else {
      for (std::int64_t j = 0; j < cols; ++j) {
        // Column j of B is contiguous in p when B is a transposed row-major matrix: read it in order.
        const T* column = b.data + p0 * b.row_stride + (j0 + jr + j) * b.col_stride;
        for (std::int64_t p = 0; p < kc; ++p) out[p * nr + j] = column[p * b.row_stride];
      }
    }
    for (std::int64_t j = cols; j < nr; ++j) {
      for (std::int64_t p = 0; p < kc; ++p) out[p * nr + j] = T(0);
    }
    out += nr * kc;
  }
}

// Portable micro-kernel: an MR x NR tile of C (mr x nr of it stored).
template <typename T, int MR, int NR>
void KernelGeneric(std::int64_t kc, const KernelOperands<T>& op, T* c, std::int64_t ldc, int mr, int nr, bool load_c) {
  T acc[MR][NR] = {};
  T b_row[NR] = {};
  for (std::int64_t p = 0; p < kc; ++p) {
    const T* b = op.b + p * op.b_depth;
    for (int j = 0; j < nr; ++j) b_row[j] = b[j];
    for (int i = 0; i < mr; ++i) {
      const T ai = op.a[i * op.a_row + p * op.a_depth];
      for (int j = 0; j < NR; ++j) acc[i][j] += ai * b_row[j];
    }
  }
  for (int i = 0; i < mr; ++i) {
    T* row = c + i * ldc;
    for (int j = 0; j < nr; ++j) row[j] = load_c ? row[j] + acc[i][j] : acc[i][j];
  }
}

__attribute__((target("avx512f"))) void KernelAvx512(std::int64_t kc, const KernelOperands<float>& op, float* c,
                                                     std::int64_t ldc, int mr, int nr, bool load_c) {
  // Rows past mr read row 0 (in bounds) and are not stored.
  const float* rows[kAvxRows];
#pragma GCC unroll 8
  for (int i = 0; i < kAvxRows; ++i) rows[i] = op.a + (i < mr ? i : 0) * op.a_row;
  const __mmask16 mask0 = static_cast<__mmask16>(nr >= 16 ? 0xFFFF : (1u << nr) - 1);
  const __mmask16 mask1 = static_cast<__mmask16>(nr >= 32 ? 0xFFFF : nr <= 16 ? 0 : (1u << (nr - 16)) - 1);
  __m512 acc[kAvxRows][2];
#pragma GCC unroll 8
  for (int i = 0; i < kAvxRows; ++i) acc[i][0] = acc[i][1] = _mm512_setzero_ps();
  const float* b = op.b;
  const std::int64_t a_depth = op.a_depth, b_depth = op.b_depth;
  for (std::int64_t p = 0; p < kc; ++p) {
    const __m512 b0 = _mm512_maskz_loadu_ps(mask0, b);
    const __m512 b1 = _mm512_maskz_loadu_ps(mask1, b + 16);
    const std::int64_t offset = p * a_depth;
#pragma GCC unroll 8
    for (int i = 0; i < kAvxRows; ++i) {
      const __m512 ai = _mm512_set1_ps(rows[i][offset]);
      acc[i][0] = _mm512_fmadd_ps(ai, b0, acc[i][0]);
      acc[i][1] = _mm512_fmadd_ps(ai, b1, acc[i][1]);
    }
    b += b_depth;
  }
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
using Kernel = void (*)(std::int64_t, const KernelOperands<T>&, T*, std::int64_t, int, int, bool);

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
  // B is packed when its columns are strided, and when enough rows of C reuse each panel to pay for
  // the copy (reading it in place then costs a TLB miss per row of a panel).
  const bool pack_b = b.col_stride != 1 || m >= kPackRows;
  // A is packed unless a kernel's rows are already side by side (A transposed), when the tile of C
  // is wide enough for the copy to pay.
  const bool pack_a = a.row_stride != 1 && n > kPackAColumns;
  const std::int64_t row_blocks = (m + kRowBlock - 1) / kRowBlock;
  const std::int64_t chunks = (n + kChunkColumns - 1) / kChunkColumns;
  ParallelOptions options = parallel;
  options.grain = 1;
  const auto body = [&](std::int64_t task_begin, std::int64_t task_end) {
    thread_local std::vector<T> packed_a, packed_b;
    if (pack_b) packed_b.resize(static_cast<std::size_t>(kChunkColumns * std::min(kDepthBlock, k)));
    if (pack_a) packed_a.resize(static_cast<std::size_t>((kRowBlock + mr) * std::min(kDepthBlock, k)));
    for (std::int64_t task = task_begin; task < task_end; ++task) {
      const std::int64_t i0 = (task / chunks) * kRowBlock, mc = std::min(kRowBlock, m - i0);
      const std::int64_t j0 = (task % chunks) * kChunkColumns, nc = std::min(kChunkColumns, n - j0);
      for (std::int64_t p0 = 0; p0 < k; p0 += kDepthBlock) {
        const std::int64_t kc = std::min(kDepthBlock, k - p0);
        if (pack_b) PackB(b, p0, kc, j0, nc, nr, packed_b.data());
        if (pack_a) PackA(a, i0, mc, p0, kc, mr, packed_a.data());
        const bool load_c = accumulate || p0 > 0;
        for (std::int64_t jr = 0; jr < nc; jr += nr) {
          KernelOperands<T> op;
          if (pack_b) {
            op.b = packed_b.data() + (jr / nr) * nr * kc;
            op.b_depth = nr;
          } else {
            op.b = b.data + p0 * b.row_stride + j0 + jr;
            op.b_depth = b.row_stride;
          }
          op.a_row = pack_a ? 1 : a.row_stride;
          op.a_depth = pack_a ? mr : a.col_stride;
          for (std::int64_t ir = 0; ir < mc; ir += mr) {
            op.a = pack_a ? packed_a.data() + ir * kc : a.data + (i0 + ir) * a.row_stride + p0 * a.col_stride;
            kernel(kc, op, c + (i0 + ir) * ldc + j0 + jr, ldc, static_cast<int>(std::min<std::int64_t>(mr, mc - ir)),
                   static_cast<int>(std::min<std::int64_t>(nr, nc - jr)), load_c);
          }
        }
      }
    }
  };
  // Handed over through a one-reference lambda, small enough for std::function to hold without
  // allocating (the batch-1 engine allocates nothing a frame).
  ParallelFor(
      0, row_blocks * chunks, [&body](std::int64_t begin, std::int64_t end) { body(begin, end); }, options);
}

}  // namespace

bool GemmUsesAvx512() {
  // HANDPOSE_DISABLE_AVX512 (any non-empty value) selects the portable kernels: for testing them on
  // AVX-512 machines, and for CPUs whose 512-bit units are slow.
  static const bool supported = [] {
    const char* disable = std::getenv("HANDPOSE_DISABLE_AVX512");
    if (disable != nullptr && *disable != '\0') return false;
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
  }();
  return supported;
}

template <>
void Gemm<float>(std::int64_t m, std::int64_t n, std::int64_t k, MatrixRef<float> a, MatrixRef<float> b,
                 bool accumulate, float* c, std::int64_t ldc, const ParallelOptions& parallel) {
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
