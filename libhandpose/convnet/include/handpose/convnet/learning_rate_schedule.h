// Learning rate of each epoch: the base rate, lowered by one of two rules and/or by steps at set epochs:
// - on a plateau of the validation loss: once `patience` epochs have passed without a new least
//   validation loss, the rate is multiplied by `factor` and the count starts again, never below
//   `min_learning_rate`;
// - by a fixed length of training (cosine annealing): the rate falls along half a cosine from the
//   base rate in epoch 1 to `min_learning_rate` in epoch `cosine_epochs`, and stays there: a rule
//   for a run whose length the time sets. On the paper's network over 36 epochs it lost to a
//   constant rate (docs/results.md, "ConvNet"): there the run is short of steps, not of
//   quiet ones;
// - steps (with the plateau rule or a constant rate, not the cosine): after each epoch listed in
//   `step_epochs` the rate is multiplied by `step_factor`, never below `min_learning_rate`. A long
//   run at one rate and then a few epochs at a fifth of it gained more on the paper's network than
//   either rule above (docs/results.md, "ConvNet").
// The paper trained with a constant rate; on the synthetic data here the loss still falls after 90
// epochs at the largest stable rate, and a lower rate late in training takes it further
// (docs/results.md, "ConvNet").
//
// The rate is a function of the losses so far (their number gives the epoch) and nothing else, so a
// run resumed from a checkpoint uses the rates an uninterrupted run would have used.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

namespace handpose {

struct LearningRateSchedule {
  // Epochs without a new least validation loss before the rate drops; 0 keeps the rate constant.
  int patience = 0;
  // Multiplier at each drop, in (0, 1).
  double factor = 0.5;
  // The rate never drops below this (>= 0); with cosine_epochs, the rate of the last epochs.
  double min_learning_rate = 0;
  // Epochs of the cosine's fall (0: off, else >= 2); patience and step_epochs must then be unset.
  int cosine_epochs = 0;
  // Epochs (1-based, strictly increasing) after which the rate is multiplied by step_factor.
  std::vector<int> step_epochs;
  // Multiplier at each step, in (0, 1).
  double step_factor = 0.2;

  void Check() const;
  nlohmann::json ToJson() const;
};

// The rate for the epoch after those whose validation losses are given (in epoch order), starting
// from base_learning_rate. With cosine_epochs, or steps alone, only the number of losses matters;
// ValidationFree gives the rule a run without validation follows.
double ScheduledLearningRate(double base_learning_rate, const LearningRateSchedule& schedule,
                             const std::vector<double>& validation_losses);

// The schedule without the plateau rule (which needs validation losses); the steps and the cosine stay.
LearningRateSchedule ValidationFree(LearningRateSchedule schedule);

}  // namespace handpose
