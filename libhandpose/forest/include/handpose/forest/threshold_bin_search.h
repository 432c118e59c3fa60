// The bin of a response among ascending thresholds: how many thresholds are <= it, the index
// std::upper_bound returns. Forest training asks this once per pixel and candidate feature (scoring
// every threshold of a candidate from one histogram of its responses), and upper_bound's
// unpredictable branches cost a third of the training's time; so the answer is looked up. The top
// bits of the response's float (sign, exponent, a few mantissa bits) name a bucket of values; a table
// holds how many thresholds lie below each bucket, and a step over the thresholds inside the bucket
// finishes the count. The bucket width is chosen so that thresholds linear in log space (the forest's)
// put at most one threshold in a bucket: one table read and one comparison. Exact for every finite
// response; infinities and NaN are not responses.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace handpose {

class ThresholdBinSearch {
 public:
  // thresholds: ascending, finite, fewer than 65,535.
  explicit ThresholdBinSearch(const std::vector<float>& thresholds);

  std::size_t Bin(float response) const {
    std::size_t bin = below_bucket_[Key(response)];
    bin += thresholds_[bin] <= response ? 1 : 0;
    while (thresholds_[bin] <= response) ++bin;
    return bin;
  }

 private:
  std::uint32_t Key(float value) const;
  float LowestOfBucket(std::uint32_t key) const;
  void FillTable();
  std::size_t MostThresholdsInABucket() const;

  std::vector<float> thresholds_;  // ascending, then +infinity
  int shift_ = 20;                 // a key is the float's bits shifted right by this
  std::vector<std::uint16_t> below_bucket_;
};

inline std::uint32_t ThresholdBinSearch::Key(float value) const { return std::bit_cast<std::uint32_t>(value) >> shift_; }

}  // namespace handpose
