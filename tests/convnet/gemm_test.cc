#include "handpose/convnet/gemm.h"

#include <gtest/gtest.h>

#include <vector>

#include "handpose/core/random.h"

namespace handpose {
namespace {

template <typename T>
std::vector<T> RandomValues(std::size_t count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<T> values(count);
  for (T& v : values) v = static_cast<T>(rng.Uniform(-1, 1));
  return values;
}

template <typename T>
void CheckAgainstNaive(std::int64_t m, std::int64_t n, std::int64_t k, bool transpose_a, bool transpose_b,
                       bool accumulate, double tolerance) {
  const std::vector<T> a = RandomValues<T>(static_cast<std::size_t>(m * k), 1);
  const std::vector<T> b = RandomValues<T>(static_cast<std::size_t>(k * n), 2);
  const std::int64_t ldc = n + 3;
  std::vector<T> c = RandomValues<T>(static_cast<std::size_t>(m * ldc), 3);
  const std::vector<T> c0 = c;
  const MatrixRef<T> va = transpose_a ? Transposed(a.data(), m) : RowMajor(a.data(), k);
  const MatrixRef<T> vb = transpose_b ? Transposed(b.data(), k) : RowMajor(b.data(), n);
  Gemm<T>(m, n, k, va, vb, accumulate, c.data(), ldc);
  for (std::int64_t i = 0; i < m; ++i) {
    for (std::int64_t j = 0; j < n; ++j) {
      double expected = accumulate ? c0[static_cast<std::size_t>(i * ldc + j)] : 0.0;
      for (std::int64_t p = 0; p < k; ++p) {
        expected += static_cast<double>(va.data[i * va.row_stride + p * va.col_stride]) *
                    static_cast<double>(vb.data[p * vb.row_stride + j * vb.col_stride]);
      }
      ASSERT_NEAR(c[static_cast<std::size_t>(i * ldc + j)], expected, tolerance)
          << m << "x" << n << "x" << k << " at " << i << "," << j;
    }
    // The padding beyond column n is untouched.
    for (std::int64_t j = n; j < ldc; ++j) {
      ASSERT_EQ(c[static_cast<std::size_t>(i * ldc + j)], c0[static_cast<std::size_t>(i * ldc + j)]);
    }
  }
}

TEST(Gemm, MatchesTheTextbookProductForEveryShapeAndTranspose) {
  // Sizes around the kernel tile (8 x 32), the packing blocks (128 rows, 256 deep, 256 columns).
  const std::int64_t shapes[][3] = {{1, 1, 1}, {7, 33, 5}, {8, 32, 256}, {9, 31, 257}, {130, 300, 20}, {3, 520, 600}};
  for (const auto& s : shapes) {
    for (int variant = 0; variant < 8; ++variant) {
      const bool ta = variant & 1, tb = variant & 2, acc = variant & 4;
      CheckAgainstNaive<float>(s[0], s[1], s[2], ta, tb, acc, 1e-4 * static_cast<double>(s[2]));
      CheckAgainstNaive<double>(s[0], s[1], s[2], ta, tb, acc, 1e-12 * static_cast<double>(s[2]));
    }
  }
}

TEST(Gemm, ZeroDepthClearsOrKeepsC) {
  std::vector<float> c = {1, 2, 3, 4};
  Gemm<float>(2, 2, 0, RowMajor<float>(nullptr, 0), RowMajor<float>(nullptr, 2), true, c.data(), 2);
  EXPECT_EQ(c, (std::vector<float>{1, 2, 3, 4}));
  Gemm<float>(2, 2, 0, RowMajor<float>(nullptr, 0), RowMajor<float>(nullptr, 2), false, c.data(), 2);
  EXPECT_EQ(c, (std::vector<float>{0, 0, 0, 0}));
}

TEST(Gemm, ResultDoesNotDependOnTheThreadCount) {
  const std::int64_t m = 70, n = 1100, k = 700;
  const std::vector<float> a = RandomValues<float>(static_cast<std::size_t>(m * k), 4);
  const std::vector<float> b = RandomValues<float>(static_cast<std::size_t>(k * n), 5);
  std::vector<float> one(static_cast<std::size_t>(m * n)), many(one.size());
  Gemm<float>(m, n, k, RowMajor(a.data(), k), RowMajor(b.data(), n), false, one.data(), n,
              {.num_threads = 1, .grain = 0});
  Gemm<float>(m, n, k, RowMajor(a.data(), k), RowMajor(b.data(), n), false, many.data(), n,
              {.num_threads = 3, .grain = 0});
  EXPECT_EQ(one, many);
}

}  // namespace
}  // namespace handpose
