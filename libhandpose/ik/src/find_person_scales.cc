#include "handpose/ik/find_person_scales.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "handpose/core/error.h"

namespace handpose {
namespace {

double Median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// Splits samples [begin, end) of the log scales where the two sides' squared deviations are least, if
// the split is kept (see the header); appends the sample indices where a person starts, in order.
void Split(const std::vector<double>& log_scales, std::size_t begin, std::size_t end, std::size_t min_samples,
           double min_change, int& people_left, std::vector<std::size_t>& starts) {
  if (people_left <= 0 || end - begin < 2 * min_samples) return;
  // Prefix sums for the squared deviations of any run.
  std::vector<double> sum(end - begin + 1, 0.0), squares(end - begin + 1, 0.0);
  for (std::size_t i = begin; i < end; ++i) {
    sum[i - begin + 1] = sum[i - begin] + log_scales[i];
    squares[i - begin + 1] = squares[i - begin] + log_scales[i] * log_scales[i];
  }
  const auto deviation = [&](std::size_t a, std::size_t b) {  // of samples [a, b), relative to begin
    const double n = static_cast<double>(b - a), s = sum[b] - sum[a];
    return squares[b] - squares[a] - s * s / n;
  };
  double best = std::numeric_limits<double>::infinity();
  std::size_t split = 0;
  for (std::size_t k = min_samples; k + min_samples <= end - begin; ++k) {
    const double cost = deviation(0, k) + deviation(k, end - begin);
    if (cost < best) {
      best = cost;
      split = begin + k;
    }
  }
  const double before = Median({log_scales.begin() + static_cast<std::ptrdiff_t>(begin),
                                log_scales.begin() + static_cast<std::ptrdiff_t>(split)});
  const double after = Median({log_scales.begin() + static_cast<std::ptrdiff_t>(split),
                               log_scales.begin() + static_cast<std::ptrdiff_t>(end)});
  if (std::abs(std::exp(after - before) - 1.0) < min_change) return;
  --people_left;
  Split(log_scales, begin, split, min_samples, min_change, people_left, starts);
  starts.push_back(split);
  Split(log_scales, split, end, min_samples, min_change, people_left, starts);
}

}  // namespace

void PersonChangeOptions::Check() const {
  CheckInput(sample_step >= 1, "PersonChangeOptions", "sample_step must be >= 1");
  CheckInput(std::isfinite(min_scale_change) && min_scale_change > 0, "PersonChangeOptions",
             "min_scale_change must be > 0");
  CheckInput(min_person_frames >= 1, "PersonChangeOptions", "min_person_frames must be >= 1");
  CheckInput(max_people >= 1, "PersonChangeOptions", "max_people must be >= 1");
}

std::vector<PersonScale> FindPersonScales(const IkObjective& objective, const std::vector<std::vector<IkTarget>>& frames,
                                          const IkSequenceOptions& options) {
  options.Check();
  CheckInput(!frames.empty(), "FindPersonScales", "no frames");
  const PersonChangeOptions& people = options.people;
  const std::size_t step = static_cast<std::size_t>(people.sample_step);
  const std::size_t samples = (frames.size() + step - 1) / step;
  std::vector<double> log_scales(samples);
  ParallelFor(
      0, static_cast<std::int64_t>(samples),
      [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t s = begin; s < end; ++s) {
          const std::size_t f = static_cast<std::size_t>(s) * step;
          CheckInput(frames[f].size() >= 3, "FindPersonScales", "frame " + std::to_string(f + 1) + " has under 3 targets");
          log_scales[static_cast<std::size_t>(s)] = std::log(FitFreeIkScale(objective, frames[f], options));
        }
      },
      options.solver.parallel);
  const std::size_t min_samples =
      std::max<std::size_t>(1, (static_cast<std::size_t>(people.min_person_frames) + step - 1) / step);
  int splits_left = people.max_people - 1;
  std::vector<std::size_t> starts;
  Split(log_scales, 0, samples, min_samples, people.min_scale_change, splits_left, starts);

  // Each change placed at the first frame after the earlier side's last sample whose fit is nearer
  // the later side's median; then each person's scale from its first frames.
  std::vector<std::size_t> first_frames = {0};
  std::vector<std::size_t> sample_bounds = {0};
  sample_bounds.insert(sample_bounds.end(), starts.begin(), starts.end());
  sample_bounds.push_back(samples);
  for (std::size_t p = 1; p + 1 < sample_bounds.size(); ++p) {
    const std::size_t s = sample_bounds[p];
    const auto side = [&](std::size_t a, std::size_t b) {
      return Median({log_scales.begin() + static_cast<std::ptrdiff_t>(a), log_scales.begin() + static_cast<std::ptrdiff_t>(b)});
    };
    const double before = side(sample_bounds[p - 1], s), after = side(s, sample_bounds[p + 1]);
    std::size_t first = s * step;
    for (std::size_t f = (s - 1) * step + 1; f < s * step; ++f) {
      if (frames[f].size() < 3) continue;
      const double log_scale = std::log(FitFreeIkScale(objective, frames[f], options));
      if (std::abs(log_scale - after) < std::abs(log_scale - before)) {
        first = f;
        break;
      }
    }
    first_frames.push_back(first);
  }
  std::vector<PersonScale> result;
  for (std::size_t p = 0; p < first_frames.size(); ++p) {
    const std::size_t end = std::min(p + 1 < first_frames.size() ? first_frames[p + 1] : frames.size(),
                                     first_frames[p] + static_cast<std::size_t>(options.scale_frames));
    const std::vector<std::vector<IkTarget>> person(frames.begin() + static_cast<std::ptrdiff_t>(first_frames[p]),
                                                    frames.begin() + static_cast<std::ptrdiff_t>(end));
    result.push_back({static_cast<int>(first_frames[p]), EstimateIkScale(objective, person, options)});
  }
  return result;
}

}  // namespace handpose
