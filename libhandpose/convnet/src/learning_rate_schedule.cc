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
  CheckInput(cosine_epochs == 0 || cosine_epochs >= 2, "LearningRateSchedule", "cosine_epochs must be 0 or >= 2");
  CheckInput(cosine_epochs == 0 || patience == 0, "LearningRateSchedule",
             "choose one rule: patience (plateaus) or cosine_epochs, not both");
}

nlohmann::json LearningRateSchedule::ToJson() const {
  return {{"patience", patience}, {"factor", factor}, {"min_learning_rate", min_learning_rate},
          {"cosine_epochs", cosine_epochs}};
}

double ScheduledLearningRate(double base_learning_rate, const LearningRateSchedule& schedule,
                             const std::vector<double>& validation_losses) {
  double rate = base_learning_rate;
  if (schedule.cosine_epochs > 0) {
    const double done = static_cast<double>(std::min<std::size_t>(validation_losses.size(),
                                                                  static_cast<std::size_t>(schedule.cosine_epochs - 1)));
    const double pi = std::acos(-1.0);
    const double fall = 0.5 * (1 + std::cos(pi * done / (schedule.cosine_epochs - 1)));
    return schedule.min_learning_rate + (base_learning_rate - schedule.min_learning_rate) * fall;
  }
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
