// The ConvNet's learning curve: training and validation loss (the L2 loss of l2_loss.h, a mean
// square error over heat-map values) against the epoch, as a CSV file and a PNG plot. The training
// loss of an epoch is the mean over its batches (augmented crops, weights changing during the
// epoch); the validation loss is measured after the epoch on the unaugmented validation crops.
#pragma once

#include <filesystem>
#include <vector>

#include "handpose/convnet/train_convnet.h"

namespace handpose {

// "epoch,training_mse,validation_mse,learning_rate", one line an epoch, atomically.
void WriteTrainingCurveCsv(const std::filesystem::path& path, const std::vector<EpochReport>& reports);
// Both losses against the epoch (log-scaled loss axis; validation drawn only if measured, the best
// epoch marked), as PNG, atomically.
void WriteTrainingCurvePlot(const std::filesystem::path& path, const std::vector<EpochReport>& reports);

}  // namespace handpose
