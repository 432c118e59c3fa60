#include "handpose/convnet/learning_rate_schedule.h"

#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

void LearningRateSchedule::Check() const {
  CheckInput(patience >= 0, "LearningRateSchedule", "patience must be >= 0");
  CheckInput(std::isfinite(factor) && factor > 0 && factor < 1, "LearningRateSchedule", "factor must be in (0, 1)");
  CheckInput(std::isfinite(min_learning_rate) && min_learning_rate >= 0, "LearningRateSchedule",
             "min_learning_rate must be >= 0");
}

nlohmann::json LearningRateSchedule::ToJson() const {
  return {{"patience", patience}, {"factor", factor}, {"min_learning_rate", min_learning_rate}};
}

double ScheduledLearningRate(double base_learning_rate, const LearningRateSchedule& schedule,
                             const std::vector<double>& validation_losses) {
  double rate = base_learning_rate;
  if (schedule.patience == 0) return rate;
  double least = 0;
  int since_least = 0;
  for (std::size_t i = 0; i < validation_losses.size(); ++i) {
    if (i == 0 || validation_losses[i] < least) {
      least = validation_losses[i];
      since_least = 0;
      continue;
    }
    if (++since_least >= schedule.patience) {
      rate = std::max(rate * schedule.factor, std::min(rate, schedule.min_learning_rate));
      since_least = 0;
    }
  }
  return rate;
}

}  // namespace handpose
