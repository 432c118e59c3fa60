#include "handpose/forest/threshold_bin_search.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "handpose/core/error.h"

namespace handpose {

ThresholdBinSearch::ThresholdBinSearch(const std::vector<float>& thresholds) : thresholds_(thresholds) {
  CheckInput(thresholds.size() < std::numeric_limits<std::uint16_t>::max(), "ThresholdBinSearch", "too many thresholds");
  CheckInput(std::is_sorted(thresholds.begin(), thresholds.end()) &&
                 std::all_of(thresholds.begin(), thresholds.end(), [](float t) { return std::isfinite(t); }),
             "ThresholdBinSearch", "thresholds must be finite and ascending");
  thresholds_.push_back(std::numeric_limits<float>::infinity());
  // The fewest mantissa bits that leave at most one threshold in a bucket (the lookup is exact either
  // way; more bits only make the table larger: 2^(9 + bits) entries).
  for (int mantissa_bits = 3;; ++mantissa_bits) {
    shift_ = 23 - mantissa_bits;
    FillTable();
    if (mantissa_bits == 10 || MostThresholdsInABucket() <= 1) break;
  }
}

// The most negative value of bucket `key`: its first float for positive keys, its last for negative
// ones (floats are sign-magnitude).
float ThresholdBinSearch::LowestOfBucket(std::uint32_t key) const {
  const bool negative = ((key << shift_) & 0x80000000u) != 0;
  return std::bit_cast<float>(negative ? ((key + 1) << shift_) - 1 : key << shift_);
}

void ThresholdBinSearch::FillTable() {
  const std::uint32_t keys = std::uint32_t{1} << (32 - shift_);
  below_bucket_.assign(keys, 0);
  const auto finite_end = thresholds_.end() - 1;
  for (std::uint32_t key = 0; key < keys; ++key) {
    const float lowest = LowestOfBucket(key);
    // Infinities and NaNs: never responses; 0 keeps the lookup in range.
    if (!std::isfinite(lowest)) continue;
    below_bucket_[key] = static_cast<std::uint16_t>(std::lower_bound(thresholds_.begin(), finite_end, lowest) - thresholds_.begin());
  }
}

std::size_t ThresholdBinSearch::MostThresholdsInABucket() const {
  std::size_t most = 0, run = 0;
  for (std::size_t i = 0; i + 1 < thresholds_.size(); ++i) {
    run = i > 0 && Key(thresholds_[i]) == Key(thresholds_[i - 1]) ? run + 1 : 1;
    most = std::max(most, run);
  }
  return most;
}

}  // namespace handpose
