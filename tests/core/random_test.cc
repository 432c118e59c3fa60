#include "handpose/core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace handpose {
namespace {

TEST(Rng, SameSeedAndStreamGiveTheSameNumbers) {
  Rng a(7, 3), b(7, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(Rng, SeedsAndStreamsAreIndependent) {
  Rng base(7, 0), other_stream(7, 1), other_seed(8, 0);
  int same_stream = 0, same_seed = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = base.NextU64();
    same_stream += x == other_stream.NextU64();
    same_seed += x == other_seed.NextU64();
  }
  EXPECT_EQ(same_stream, 0);
  EXPECT_EQ(same_seed, 0);
}

TEST(Rng, KnownValuesPinTheGeneratorAcrossPlatforms) {
  // Any change to the generator or its seeding changes every seeded result of the project: it must be
  // deliberate, so the first outputs are pinned.
  Rng rng(2014);
  EXPECT_EQ(rng.NextU64(), 12859493856127387279ULL);
  EXPECT_EQ(rng.NextU64(), 10782375614937740755ULL);
  EXPECT_EQ(rng.NextU64(), 17292137638985197772ULL);
  Rng stream(2014, 7);
  EXPECT_DOUBLE_EQ(stream.Uniform(), 0.74146131025568751);
  EXPECT_DOUBLE_EQ(stream.Normal(), -0.052214775757139668);
}

TEST(Rng, UniformAndNormalHaveTheRightMoments) {
  Rng rng(123);
  constexpr int kSamples = 200000;
  double sum = 0, sum_sq = 0, nsum = 0, nsum_sq = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
    const double n = rng.Normal(2.0, 3.0);
    nsum += n;
    nsum_sq += n * n;
  }
  const double mean = sum / kSamples, var = sum_sq / kSamples - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(var, 1.0 / 12, 0.002);
  const double nmean = nsum / kSamples, nvar = nsum_sq / kSamples - nmean * nmean;
  EXPECT_NEAR(nmean, 2.0, 0.03);
  EXPECT_NEAR(std::sqrt(nvar), 3.0, 0.03);
}

TEST(Rng, UniformIndexCoversTheRangeEvenly) {
  Rng rng(5);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) counts[rng.UniformIndex(7)]++;
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

TEST(Rng, SplitStreamsDifferFromTheParent) {
  Rng parent(9);
  Rng child = parent.Split(1);
  EXPECT_NE(parent.NextU64(), child.NextU64());
}

}  // namespace
}  // namespace handpose
