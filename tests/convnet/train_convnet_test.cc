#include "handpose/convnet/train_convnet.h"

#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"
#include "testing/temp_dir.h"

namespace handpose {
namespace {

// Crops of 16 x 16 (background 1) with three dark blobs; the blobs' centres are the keypoints.
std::vector<CropSample> BlobSamples(int count, std::uint64_t seed) {
  std::vector<CropSample> samples;
  Rng rng(seed);
  for (int i = 0; i < count; ++i) {
    CropSample sample;
    sample.depth = cv::Mat(16, 16, CV_32FC1, cv::Scalar(1.0f));
    for (int k = 0; k < 3; ++k) {
      const double x = rng.Uniform(3, 12), y = rng.Uniform(3, 12);  // one draw after the other
      const Eigen::Vector2d p(x, y);
      cv::circle(sample.depth, cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))), 1,
                 cv::Scalar(0.3 + 0.2 * k), cv::FILLED);
      sample.keypoints.push_back(p);
    }
    samples.push_back(sample);
  }
  return samples;
}

ConvNetModel SmallUntrainedModel() {
  ConvNetModel model;
  model.architecture = SmallArchitecture();
  model.preprocessing.input_size = 16;
  model.preprocessing.lcn_kernel = 3;
  model.preprocessing.lcn_sigma = 1;
  return model;
}

TrainConvNetOptions SmallOptions() {
  TrainConvNetOptions options;
  options.epochs = 4;
  options.batch = 8;
  options.heatmap_sigma = 0.7;
  options.seed = 3;
  return options;
}

// A run of options.epochs interrupted after stop_epoch and resumed from its checkpoint (in a fresh
// folder): the resumed model, and the reports of all epochs.
std::pair<ConvNetModel, std::vector<EpochReport>> TrainInterruptedAndResumed(const std::vector<CropSample>& training,
                                                                             const std::vector<CropSample>& validation,
                                                                             TrainConvNetOptions options, int stop_epoch) {
  testing::TempDir dir;
  options.checkpoint = dir / "checkpoint.bin";
  const int epochs = options.epochs;
  options.epochs = stop_epoch;
  ConvNetModel first = SmallUntrainedModel();
  TrainConvNet(first, training, validation, options);
  options.epochs = epochs;
  ConvNetModel resumed = SmallUntrainedModel();
  std::vector<EpochReport> reports = TrainConvNet(resumed, training, validation, options);
  return {std::move(resumed), std::move(reports)};
}

// The resumed run took the uninterrupted one's rates and ended with its weights.
void ExpectSameRun(const ConvNetModel& full, const std::vector<EpochReport>& all, const ConvNetModel& resumed,
                   const std::vector<EpochReport>& after) {
  ASSERT_EQ(after.size(), all.size());
  for (std::size_t e = 0; e < all.size(); ++e) EXPECT_EQ(after[e].learning_rate, all[e].learning_rate) << "epoch " << e + 1;
  EXPECT_EQ(resumed.parameters.tensors, full.parameters.tensors);
}

TEST(TrainConvNet, LossFallsAndTheRunIsRecorded) {
  ConvNetModel model = SmallUntrainedModel();
  const std::vector<CropSample> training = BlobSamples(64, 1), validation = BlobSamples(12, 2);
  std::int64_t last_done = 0, last_total = 0;
  TrainConvNetOptions options = SmallOptions();
  options.epochs = 8;
  const std::vector<EpochReport> reports =
      TrainConvNet(model, training, validation, options, [&](std::int64_t done, std::int64_t total) {
        last_done = done;
        last_total = total;
      });
  ASSERT_EQ(reports.size(), 8u);
  EXPECT_EQ(last_done, 8 * 8);
  EXPECT_EQ(last_total, 8 * 8);
  EXPECT_LT(reports.back().training_loss, 0.8 * reports.front().training_loss);
  EXPECT_LT(reports.back().validation_loss, 0.8 * reports.front().validation_loss);
  EXPECT_GT(reports.back().validation_loss, 0);
  EXPECT_EQ(model.training.at("reports").size(), 8u);
  EXPECT_EQ(model.training.at("batch"), 8);
}

TEST(TrainConvNet, SameResultForAnyThreadCountAndAfterResuming) {
  const std::vector<CropSample> training = BlobSamples(40, 4);
  TrainConvNetOptions options = SmallOptions();
  options.epochs = 2;
  ConvNetModel serial = SmallUntrainedModel(), parallel = SmallUntrainedModel();
  options.parallel.num_threads = 1;
  TrainConvNet(serial, training, {}, options);
  options.parallel.num_threads = 3;
  TrainConvNet(parallel, training, {}, options);
  EXPECT_EQ(serial.parameters.tensors, parallel.parameters.tensors);

  // One epoch, "interrupted", then resumed to two from the checkpoint.
  testing::TempDir dir;
  options.checkpoint = dir / "checkpoint.bin";
  options.epochs = 1;
  ConvNetModel first = SmallUntrainedModel();
  TrainConvNet(first, training, {}, options);
  options.epochs = 2;
  ConvNetModel resumed = SmallUntrainedModel();
  const std::vector<EpochReport> reports = TrainConvNet(resumed, training, {}, options);
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(resumed.parameters.tensors, serial.parameters.tensors);
  // A checkpoint of another network is refused.
  ConvNetModel other = SmallUntrainedModel();
  other.architecture.fc_sizes[0] = 21;
  options.epochs = 3;
  EXPECT_THROW(TrainConvNet(other, training, {}, options), Error);
}

TEST(TrainConvNet, DropoutChangesTheRunButNotItsDeterminism) {
  const std::vector<CropSample> training = BlobSamples(40, 4), validation = BlobSamples(12, 5);
  TrainConvNetOptions options = SmallOptions();
  options.epochs = 2;
  ConvNetModel plain = SmallUntrainedModel();
  const std::vector<EpochReport> plain_reports = TrainConvNet(plain, training, validation, options);
  options.dropout = 0.3;
  ConvNetModel serial = SmallUntrainedModel(), parallel = SmallUntrainedModel();
  options.parallel.num_threads = 1;
  const std::vector<EpochReport> reports = TrainConvNet(serial, training, validation, options);
  options.parallel.num_threads = 3;
  TrainConvNet(parallel, training, validation, options);
  EXPECT_EQ(serial.parameters.tensors, parallel.parameters.tensors);
  EXPECT_NE(serial.parameters.tensors, plain.parameters.tensors);
  EXPECT_NE(reports[0].training_loss, plain_reports[0].training_loss);
  EXPECT_EQ(serial.training.at("dropout"), 0.3);
  // Resumed from a checkpoint, the masks of the second epoch are those of an uninterrupted run.
  const auto [resumed, after] = TrainInterruptedAndResumed(training, validation, options, 1);
  ExpectSameRun(serial, reports, resumed, after);
  options.dropout = 1.0;
  EXPECT_THROW(options.Check(), Error);
}

TEST(TrainConvNet, AdamLowersTheLossAndResumesToTheSameWeights) {
  const std::vector<CropSample> training = BlobSamples(40, 4), validation = BlobSamples(12, 2);
  TrainConvNetOptions options = SmallOptions();
  options.optimizer = ConvNetOptimizer::kAdam;
  options.adam.learning_rate = 0.002;
  options.epochs = 6;
  ConvNetModel whole = SmallUntrainedModel();
  const std::vector<EpochReport> reports = TrainConvNet(whole, training, validation, options);
  EXPECT_LT(reports.back().training_loss, 0.8 * reports.front().training_loss);
  EXPECT_EQ(whole.training.at("optimizer"), "adam");
  EXPECT_EQ(whole.training.at("adam").at("learning_rate"), 0.002);

  testing::TempDir dir;
  options.checkpoint = dir / "checkpoint.bin";
  options.epochs = 3;
  ConvNetModel first = SmallUntrainedModel();
  TrainConvNet(first, training, validation, options);
  options.epochs = 6;
  ConvNetModel resumed = SmallUntrainedModel();
  ASSERT_EQ(TrainConvNet(resumed, training, validation, options).size(), 6u);
  EXPECT_EQ(resumed.parameters.tensors, whole.parameters.tensors) << "the moments and the step count are resumed";
  // An Adam checkpoint does not resume an SGD run.
  options.optimizer = ConvNetOptimizer::kSgdMomentum;
  options.epochs = 7;
  ConvNetModel sgd = SmallUntrainedModel();
  EXPECT_THROW(TrainConvNet(sgd, training, validation, options), Error);
}

// Training crops, and validation crops whose keypoints do not match them: the validation loss soon
// stops falling.
struct PlateauScenario {
  std::vector<CropSample> training = BlobSamples(32, 5);
  std::vector<CropSample> validation = BlobSamples(8, 6);
  PlateauScenario() {
    for (std::size_t i = 0; i < validation.size(); ++i) validation[i].keypoints = training[i].keypoints;
  }
};

TEST(TrainConvNet, EarlyStoppingKeepsTheBestEpochAndResumesAlike) {
  const PlateauScenario scenario;
  const std::vector<CropSample>& training = scenario.training;
  const std::vector<CropSample>& validation = scenario.validation;
  TrainConvNetOptions options = SmallOptions();
  options.epochs = 12;
  options.sgd.learning_rate = 0.5;
  options.keep_best_weights = false;
  ConvNetModel full = SmallUntrainedModel();
  const std::vector<EpochReport> all = TrainConvNet(full, training, validation, options);
  // Where a patience of 2 must stop, from the uninterrupted run's reports.
  options.early_stopping_patience = 2;
  int stop = options.epochs;
  for (int e = 1; e <= options.epochs; ++e) {
    if (e - BestEpoch(std::vector<EpochReport>(all.begin(), all.begin() + e)) >= 2) {
      stop = e;
      break;
    }
  }
  ASSERT_LT(stop, options.epochs) << "the scenario must stop early";
  const int best = BestEpoch(std::vector<EpochReport>(all.begin(), all.begin() + stop));
  ConvNetModel at_best = SmallUntrainedModel();
  TrainConvNetOptions plain = options;
  plain.early_stopping_patience = 0;
  plain.epochs = best;
  TrainConvNet(at_best, training, validation, plain);

  options.keep_best_weights = true;
  ConvNetModel stopped = SmallUntrainedModel();
  std::vector<int> epochs_seen;
  NetworkParameters<float> last_handed_over;
  const std::vector<EpochReport> reports =
      TrainConvNet(stopped, training, validation, options, {},
                   [&](const std::vector<EpochReport>& so_far, const NetworkParameters<float>& final_weights) {
                     epochs_seen.push_back(so_far.back().epoch);
                     last_handed_over = final_weights;
                   });
  EXPECT_EQ(static_cast<int>(reports.size()), stop);
  ASSERT_EQ(static_cast<int>(epochs_seen.size()), stop) << "the callback runs once an epoch";
  for (int e = 0; e < stop; ++e) EXPECT_EQ(epochs_seen[e], e + 1);
  EXPECT_EQ(last_handed_over.tensors, at_best.parameters.tensors) << "the weights the run would end with: the best";
  EXPECT_EQ(stopped.training.at("best_epoch"), best);
  EXPECT_TRUE(stopped.training.at("stopped_early").get<bool>());
  EXPECT_EQ(stopped.parameters.tensors, at_best.parameters.tensors) << "the best epoch's weights";

  // Interrupted after one epoch and resumed: the same end.
  testing::TempDir dir;
  options.checkpoint = dir / "checkpoint.bin";
  options.epochs = 1;
  ConvNetModel first = SmallUntrainedModel();
  TrainConvNet(first, training, validation, options);
  options.epochs = 12;
  ConvNetModel resumed = SmallUntrainedModel();
  EXPECT_EQ(static_cast<int>(TrainConvNet(resumed, training, validation, options).size()), stop);
  EXPECT_EQ(resumed.parameters.tensors, at_best.parameters.tensors);
}

TEST(TrainConvNet, RejectsMismatchedInputs) {
  const std::vector<CropSample> training = BlobSamples(16, 5);
  ConvNetModel model = SmallUntrainedModel();
  model.preprocessing.input_size = 32;  // the banks take 16 px
  EXPECT_THROW(TrainConvNet(model, training, {}, SmallOptions()), Error);
  model = SmallUntrainedModel();
  std::vector<CropSample> bad = training;
  bad[3].keypoints.pop_back();
  EXPECT_THROW(TrainConvNet(model, bad, {}, SmallOptions()), Error);
  TrainConvNetOptions too_big = SmallOptions();
  too_big.batch = 17;
  EXPECT_THROW(TrainConvNet(model, training, {}, too_big), Error);
}

TEST(TrainConvNet, StopsTheBatchThreadCleanlyWhenTrainingFails) {
  // A failure in the training loop (here the progress callback) leaves with the error while the
  // background thread is blocked on a full queue; it must be stopped and joined, not left running.
  const std::vector<CropSample> training = BlobSamples(64, 7);
  ConvNetModel model = SmallUntrainedModel();
  TrainConvNetOptions options = SmallOptions();
  options.prefetch_batches = 1;
  int calls = 0;
  EXPECT_THROW(TrainConvNet(model, training, {}, options,
                            [&](std::int64_t, std::int64_t) {
                              if (++calls == 2) throw Error("stop here");
                            }),
               Error);
  EXPECT_EQ(calls, 2);
}

TEST(AugmentCrop, MovesPixelsAndKeypointsTogether) {
  const CropSample sample = BlobSamples(1, 6)[0];
  AugmentationOptions options;
  options.max_rotation_deg = 30;
  options.max_shift_px = 2;
  Rng rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    const CropSample moved = AugmentCrop(sample, options, rng);
    ASSERT_EQ(moved.keypoints.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      // Each blob (darker than the background) is found where its keypoint went.
      const Eigen::Vector2d& p = moved.keypoints[k];
      const float value =
          moved.depth.at<float>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())));
      EXPECT_LT(value, 0.95f) << "keypoint " << k << " at " << p.transpose();
    }
  }
  options.min_scale = 2;
  options.max_scale = 1;
  EXPECT_THROW(AugmentCrop(sample, options, rng), Error);
}

TEST(ScheduledLearningRate, DropsAfterEachPlateauAndNeverBelowTheFloor) {
  LearningRateSchedule schedule;
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(2, schedule, {5, 6, 7, 8}), 2) << "patience 0: constant";
  schedule.patience = 2;
  schedule.factor = 0.5;
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(2, schedule, {}), 2);
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(2, schedule, {5, 4, 3}), 2) << "still falling";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(2, schedule, {5, 6}), 2) << "one epoch without progress";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(2, schedule, {5, 6, 5}), 1) << "equal is no progress";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(2, schedule, {5, 6, 6, 4, 7}), 1) << "the count restarts at a new least";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(2, schedule, {5, 6, 6, 7, 7}), 0.5) << "a second plateau";
  schedule.min_learning_rate = 0.8;
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(2, schedule, {5, 6, 6, 7, 7, 8, 8}), 0.8);
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(0.5, schedule, {5, 6, 6}), 0.5) << "a base under the floor stays";
  schedule.factor = 1;
  EXPECT_THROW(schedule.Check(), Error);
}

TEST(ScheduledLearningRate, CosineFallsFromTheBaseToTheFloorAndStays) {
  LearningRateSchedule schedule;
  schedule.cosine_epochs = 5;
  schedule.min_learning_rate = 1;
  EXPECT_NO_THROW(schedule.Check());
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(3, schedule, {}), 3) << "epoch 1: the base";
  EXPECT_NEAR(ScheduledLearningRate(3, schedule, {9, 9}), 2, 1e-12) << "epoch 3 of 5: half way";
  EXPECT_NEAR(ScheduledLearningRate(3, schedule, {9}), 1 + 2 * 0.5 * (1 + std::cos(std::acos(-1.0) / 4)), 1e-12);
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(3, schedule, {9, 8, 7, 6}), 1) << "epoch 5: the floor";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(3, schedule, {9, 8, 7, 6, 5, 4}), 1) << "after: stays";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(3, schedule, {1, 9, 9}), ScheduledLearningRate(3, schedule, {9, 1, 0}))
      << "the losses do not matter";
  schedule.patience = 2;
  EXPECT_THROW(schedule.Check(), Error) << "both rules";
  schedule.patience = 0;
  schedule.cosine_epochs = 1;
  EXPECT_THROW(schedule.Check(), Error);
}

TEST(ScheduledLearningRate, StepsAfterTheListedEpochsAloneOrWithPlateaus) {
  LearningRateSchedule schedule;
  schedule.step_epochs = {2, 4};
  schedule.step_factor = 0.25;
  EXPECT_NO_THROW(schedule.Check());
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(8, schedule, {}), 8) << "epoch 1";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(8, schedule, {5, 4}), 2) << "epoch 3: after the first step";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(8, schedule, {5, 4, 3}), 2) << "epoch 4";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(8, schedule, {5, 4, 3, 2, 1, 0}), 0.5) << "after both steps";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(8, schedule, {1, 9, 9, 9}), ScheduledLearningRate(8, schedule, {9, 1, 0, 0}))
      << "without patience the losses do not matter";
  schedule.min_learning_rate = 1;
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(8, schedule, {5, 4, 3, 2}), 1) << "never below the floor";
  schedule.min_learning_rate = 0;
  schedule.patience = 1;
  schedule.factor = 0.5;
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(8, schedule, {5, 6}), 1) << "a plateau drop and a step after epoch 2";
  EXPECT_DOUBLE_EQ(ScheduledLearningRate(8, schedule, {5, 4, 3, 2}), 0.5) << "steps only, the loss still falling";
  EXPECT_DOUBLE_EQ(ValidationFree(schedule).patience, 0);
  EXPECT_EQ(ValidationFree(schedule).step_epochs, schedule.step_epochs);

  schedule.step_epochs = {3, 3};
  EXPECT_THROW(schedule.Check(), Error) << "not increasing";
  schedule.step_epochs = {0};
  EXPECT_THROW(schedule.Check(), Error) << "epochs count from 1";
  schedule.step_epochs = {3};
  schedule.step_factor = 1;
  EXPECT_THROW(schedule.Check(), Error);
  schedule.step_factor = 0.2;
  schedule.patience = 0;
  schedule.cosine_epochs = 5;
  EXPECT_THROW(schedule.Check(), Error) << "not with the cosine";
}

TEST(TrainConvNet, LowersTheRateOnPlateausAndResumesOnTheSameSchedule) {
  const PlateauScenario scenario;
  const std::vector<CropSample>& training = scenario.training;
  const std::vector<CropSample>& validation = scenario.validation;
  TrainConvNetOptions options = SmallOptions();
  options.epochs = 10;
  options.sgd.learning_rate = 0.5;
  options.learning_rate_schedule.patience = 1;
  options.learning_rate_schedule.factor = 0.25;
  ConvNetModel full = SmallUntrainedModel();
  const std::vector<EpochReport> all = TrainConvNet(full, training, validation, options);
  ASSERT_EQ(all.size(), 10u);
  std::vector<double> losses;
  for (const EpochReport& r : all) {
    EXPECT_DOUBLE_EQ(r.learning_rate, ScheduledLearningRate(0.5, options.learning_rate_schedule, losses));
    losses.push_back(r.validation_loss);
  }
  EXPECT_LT(all.back().learning_rate, 0.5) << "the scenario must reach a plateau";

  const auto [resumed, after] = TrainInterruptedAndResumed(training, validation, options, 4);
  ExpectSameRun(full, all, resumed, after);
}

TEST(TrainConvNet, StepsTheRateWithoutValidationAndResumesOnTheSameSteps) {
  const std::vector<CropSample> training = BlobSamples(32, 6);
  TrainConvNetOptions options = SmallOptions();
  options.sgd.learning_rate = 0.4;
  options.epochs = 4;
  options.learning_rate_schedule.patience = 2;  // ignored without validation; the steps are not
  options.learning_rate_schedule.step_epochs = {2};
  options.learning_rate_schedule.step_factor = 0.25;
  ConvNetModel full = SmallUntrainedModel();
  const std::vector<EpochReport> all = TrainConvNet(full, training, {}, options);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_DOUBLE_EQ(all[0].learning_rate, 0.4);
  EXPECT_DOUBLE_EQ(all[1].learning_rate, 0.4);
  EXPECT_DOUBLE_EQ(all[2].learning_rate, 0.1) << "after epoch 2";
  EXPECT_DOUBLE_EQ(all[3].learning_rate, 0.1);
  EXPECT_EQ(full.training.at("learning_rate_schedule").at("step_epochs"), nlohmann::json::array({2}));

  const auto [resumed, after] = TrainInterruptedAndResumed(training, {}, options, 2);
  ExpectSameRun(full, all, resumed, after);
}

TEST(TrainConvNet, FollowsTheCosineWithoutValidation) {
  const std::vector<CropSample> training = BlobSamples(32, 6);
  TrainConvNetOptions options = SmallOptions();
  options.sgd.learning_rate = 0.4;
  options.learning_rate_schedule.cosine_epochs = 3;
  options.learning_rate_schedule.min_learning_rate = 0.1;
  ConvNetModel model = SmallUntrainedModel();
  const std::vector<EpochReport> reports = TrainConvNet(model, training, {}, options);
  ASSERT_EQ(reports.size(), 4u);
  EXPECT_DOUBLE_EQ(reports[0].learning_rate, 0.4);
  EXPECT_NEAR(reports[1].learning_rate, 0.25, 1e-12) << "half way";
  EXPECT_NEAR(reports[2].learning_rate, 0.1, 1e-12);
  EXPECT_NEAR(reports[3].learning_rate, 0.1, 1e-12) << "the floor after the fall";
  EXPECT_EQ(model.training.at("learning_rate_schedule").at("cosine_epochs"), 3);
}

}  // namespace
}  // namespace handpose
