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
  CheckInput(cosine_epochs == 0 || step_epochs.empty(), "LearningRateSchedule",
             "step_epochs go with a constant rate or patience (plateaus), not with cosine_epochs");
  for (std::size_t i = 0; i < step_epochs.size(); ++i) {
    CheckInput(step_epochs[i] >= 1 && (i == 0 || step_epochs[i] > step_epochs[i - 1]), "LearningRateSchedule",
               "step_epochs must be >= 1 and strictly increasing");
  }
  CheckInput(std::isfinite(step_factor) && step_factor > 0 && step_factor < 1, "LearningRateSchedule",
             "step_factor must be in (0, 1)");
}

nlohmann::json LearningRateSchedule::ToJson() const {
  return {{"patience", patience}, {"factor", factor}, {"min_learning_rate", min_learning_rate},
          {"cosine_epochs", cosine_epochs}, {"step_epochs", step_epochs}, {"step_factor", step_factor}};
}

LearningRateSchedule ValidationFree(LearningRateSchedule schedule) {
  schedule.patience = 0;
  return schedule;
}

namespace {

// rate x multiplier, but never below min(rate, floor): a rate already under the floor stays.
double Lowered(double rate, double multiplier, double floor) { return std::max(rate * multiplier, std::min(rate, floor)); }

}  // namespace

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
  double least = 0;
  int since_least = 0;
  std::size_t next_step = 0;
  for (std::size_t i = 0; i < validation_losses.size(); ++i) {
    const int epoch = static_cast<int>(i) + 1;
    if (schedule.patience > 0) {
      if (i == 0 || validation_losses[i] < least) {
        least = validation_losses[i];
        since_least = 0;
      } else if (++since_least >= schedule.patience) {
        rate = Lowered(rate, schedule.factor, schedule.min_learning_rate);
        since_least = 0;
      }
    }
    if (next_step < schedule.step_epochs.size() && schedule.step_epochs[next_step] == epoch) {
      rate = Lowered(rate, schedule.step_factor, schedule.min_learning_rate);
      ++next_step;
    }
  }
  return rate;
}

}  // namespace handpose
