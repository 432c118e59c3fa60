#include "handpose/convnet/train_convnet.h"

#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <numeric>
#include <optional>
#include <thread>

#include "handpose/convnet/heatmap_targets.h"
#include "handpose/convnet/l2_loss.h"
#include "handpose/convnet/network_pass.h"
#include "handpose/convnet/preprocess_hand.h"
#include "handpose/core/binary_file.h"
#include "handpose/core/error.h"
#include "handpose/core/json_error_text.h"

namespace handpose {
namespace {

constexpr int kCheckpointVersion = 2;
constexpr std::string_view kCheckpointKind = "convnet_checkpoint";

// Stream ids: shuffles, augmentation and dropout never share a stream.
constexpr std::uint64_t kShuffleStream = 1ULL << 62;
std::uint64_t AugmentationStream(int epoch, std::int64_t position) {
  return (static_cast<std::uint64_t>(epoch) << 32) + static_cast<std::uint64_t>(position);
}
std::uint64_t DropoutStream(int epoch, std::int64_t batch) { return (1ULL << 63) + AugmentationStream(epoch, batch); }

// The network's inputs (one buffer a bank, image after image) and targets of a batch.
struct Batch {
  std::vector<std::vector<float>> inputs;
  std::vector<float> targets;
  // 0 / 1 an output when a sample trains one heat map only (CropSample::only_heatmap); else empty.
  std::vector<float> mask;
};

// The batch's loss (L2Loss, or MaskedL2Loss over its mask) over its first `outputs` values.
double BatchLoss(const Batch& batch, std::int64_t outputs, const float* y, float* d_y) {
  if (batch.mask.empty()) return L2Loss<float>(outputs, y, batch.targets.data(), d_y);
  return MaskedL2Loss<float>(outputs, y, batch.targets.data(), batch.mask.data(), d_y);
}

void CheckSamples(const std::vector<CropSample>& samples, const ConvNetModel& model, const std::string& which) {
  const int size = model.preprocessing.input_size;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    CheckInput(samples[i].depth.type() == CV_32FC1 && samples[i].depth.rows == size && samples[i].depth.cols == size,
               "train-convnet",
               which + " sample " + std::to_string(i) + " needs a CV_32FC1 crop of " + std::to_string(size) + "^2");
    CheckInput(static_cast<int>(samples[i].keypoints.size()) == model.architecture.heatmaps, "train-convnet",
               which + " sample " + std::to_string(i) + " needs " + std::to_string(model.architecture.heatmaps) +
                   " keypoints");
  }
}

// Batch of samples[order[first .. first + batch)] (indices wrap for a padded validation batch).
Batch MakeBatch(const std::vector<CropSample>& samples, const std::vector<std::int64_t>& order, std::int64_t first,
                int batch, const ConvNetModel& model, const TrainConvNetOptions& options, bool augment, int epoch) {
  const NetworkArchitecture& arch = model.architecture;
  Batch out;
  for (const BankArchitecture& bank : arch.banks) {
    out.inputs.emplace_back(static_cast<std::size_t>(batch) * bank.input_size * bank.input_size);
  }
  const std::size_t plane = static_cast<std::size_t>(arch.OutputSize());
  out.targets.resize(static_cast<std::size_t>(batch) * plane);
  const double to_heatmap = static_cast<double>(arch.heatmap_size) / model.preprocessing.input_size;
  for (int i = 0; i < batch; ++i) {
    const std::int64_t position = (first + i) % static_cast<std::int64_t>(order.size());
    const CropSample& original = samples[static_cast<std::size_t>(order[static_cast<std::size_t>(position)])];
    CropSample moved;
    if (augment) {
      Rng rng(options.seed, AugmentationStream(epoch, position));
      moved = AugmentCrop(original, options.augmentation, rng);
    }
    const CropSample& sample = augment ? moved : original;
    const std::vector<cv::Mat> pyramid = MakeInputPyramid(sample.depth, model.preprocessing);
    for (std::size_t b = 0; b < pyramid.size(); ++b) {
      const cv::Mat level = pyramid[b].isContinuous() ? pyramid[b] : pyramid[b].clone();
      const std::size_t count = level.total();
      std::memcpy(out.inputs[b].data() + static_cast<std::size_t>(i) * count, level.ptr<float>(),
                  count * sizeof(float));
    }
    std::vector<Eigen::Vector2d> heat;
    for (const Eigen::Vector2d& p : sample.keypoints) heat.push_back((p.array() + 0.5) * to_heatmap - 0.5);
    const std::vector<float> maps = MakeHeatmapTargets(heat, arch.heatmap_size, options.heatmap_sigma);
    std::copy(maps.begin(), maps.end(), out.targets.begin() + static_cast<std::ptrdiff_t>(i * plane));
    if (sample.only_heatmap >= 0) {
      CheckInput(sample.only_heatmap < arch.heatmaps, "train-convnet", "a sample trains a heat map the network lacks");
      if (out.mask.empty()) out.mask.assign(out.targets.size(), 1.0f);
      const std::size_t map = static_cast<std::size_t>(arch.heatmap_size) * static_cast<std::size_t>(arch.heatmap_size);
      auto first_of_sample = out.mask.begin() + static_cast<std::ptrdiff_t>(i * plane);
      std::fill(first_of_sample, first_of_sample + static_cast<std::ptrdiff_t>(plane), 0.0f);
      auto first_of_map = first_of_sample + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(sample.only_heatmap) * map);
      std::fill(first_of_map, first_of_map + static_cast<std::ptrdiff_t>(map), 1.0f);
    }
  }
  return out;
}

// Prepares the batches of one epoch on a background thread, at most `capacity` ahead. The
// destructor stops and joins the thread whatever state it is in.
class BatchProducer {
 public:
  BatchProducer(std::function<Batch(std::int64_t)> make, std::int64_t count, int capacity)
      : make_(std::move(make)),
        count_(count),
        capacity_(static_cast<std::size_t>(capacity)),
        thread_([this] { Run(); }) {}
  ~BatchProducer() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
  BatchProducer(const BatchProducer&) = delete;
  BatchProducer& operator=(const BatchProducer&) = delete;

  // The next batch, in order; rethrows an error of the producer.
  Batch Next() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !ready_.empty() || error_ != nullptr; });
    if (ready_.empty()) std::rethrow_exception(error_);
    Batch batch = std::move(ready_.front());
    ready_.pop_front();
    changed_.notify_all();
    return batch;
  }

 private:
  void Run() {
    try {
      for (std::int64_t b = 0; b < count_; ++b) {
        {
          std::unique_lock<std::mutex> lock(mutex_);
          changed_.wait(lock, [&] { return stop_ || ready_.size() < capacity_; });
          if (stop_) return;
        }
        Batch batch = make_(b);
        std::lock_guard<std::mutex> lock(mutex_);
        ready_.push_back(std::move(batch));
        changed_.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      changed_.notify_all();
    }
  }

  std::function<Batch(std::int64_t)> make_;
  std::int64_t count_;
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Batch> ready_;
  std::exception_ptr error_;
  bool stop_ = false;
  std::thread thread_;  // last: starts after everything it uses
};

std::vector<const float*> Pointers(const Batch& batch) {
  std::vector<const float*> pointers;
  for (const std::vector<float>& input : batch.inputs) pointers.push_back(input.data());
  return pointers;
}

double ValidationLoss(const ConvNetModel& model, const std::vector<CropSample>& validation, NetworkPass<float>& pass,
                      const TrainConvNetOptions& options) {
  if (validation.empty()) return 0;
  std::vector<std::int64_t> order(validation.size());
  std::iota(order.begin(), order.end(), 0);
  const std::int64_t outputs = model.architecture.OutputSize();
  double sum = 0;
  for (std::int64_t first = 0; first < static_cast<std::int64_t>(validation.size()); first += options.batch) {
    const Batch batch = MakeBatch(validation, order, first, options.batch, model, options, false, 0);
    const float* y = pass.Forward(model.parameters, Pointers(batch), options.parallel);
    const std::int64_t real =
        std::min<std::int64_t>(options.batch, static_cast<std::int64_t>(validation.size()) - first);
    sum += BatchLoss(batch, real * outputs, y, nullptr) * static_cast<double>(real);
  }
  return sum / static_cast<double>(validation.size());
}

// The optimiser's state between steps: SGD's velocity, or Adam's moments and step count.
struct OptimizerState {
  NetworkParameters<float> velocity;
  AdamState<float> adam;
};

std::string_view OptimizerName(ConvNetOptimizer optimizer) {
  return optimizer == ConvNetOptimizer::kAdam ? "adam" : "sgd_momentum";
}

void WriteCheckpoint(const std::filesystem::path& path, const ConvNetModel& model, ConvNetOptimizer optimizer,
                     const OptimizerState& state, const std::vector<EpochReport>& reports,
                     const NetworkParameters<float>& best) {
  VersionedFile file;
  file.kind = kCheckpointKind;
  file.version = kCheckpointVersion;
  file.metadata = {{"architecture", model.architecture.ToJson()},
                   {"reports", ReportsToJson(reports)},
                   {"optimizer", OptimizerName(optimizer)},
                   {"adam_steps", state.adam.steps},
                   {"best_weights", !best.tensors.empty()}};
  // Weights, the optimiser's one or two tensors a weight, and the best weights: sized before writing.
  std::size_t floats = 0, tensors = 0;
  for (const std::vector<float>& tensor : model.parameters.tensors) floats += tensor.size(), ++tensors;
  const std::size_t copies = (optimizer == ConvNetOptimizer::kAdam ? 3 : 2) + (best.tensors.empty() ? 0 : 1);
  BinaryWriter writer;
  writer.Reserve(copies * (floats * sizeof(float) + tensors * sizeof(std::uint64_t)));
  for (const std::vector<float>& tensor : model.parameters.tensors) writer.WriteArray<float>(tensor);
  if (optimizer == ConvNetOptimizer::kAdam) {
    for (const std::vector<float>& tensor : state.adam.first_moment.tensors) writer.WriteArray<float>(tensor);
    for (const std::vector<float>& tensor : state.adam.second_moment.tensors) writer.WriteArray<float>(tensor);
  } else {
    for (const std::vector<float>& tensor : state.velocity.tensors) writer.WriteArray<float>(tensor);
  }
  for (const std::vector<float>& tensor : best.tensors) writer.WriteArray<float>(tensor);
  file.payload = writer.TakeBytes();
  WriteVersionedFile(path, file);
}

// Loads weights, the optimiser's state, reports and the best weights (if kept) from a checkpoint of
// the same architecture and optimiser (checkpoints written before Adam existed hold SGD's).
void ReadCheckpoint(const std::filesystem::path& path, ConvNetModel& model, ConvNetOptimizer optimizer,
                    OptimizerState& state, std::vector<EpochReport>& reports, NetworkParameters<float>& best) {
  const VersionedFile file = ReadVersionedFile(path, kCheckpointKind, kCheckpointVersion);
  if (file.metadata.value("architecture", nlohmann::json()) != model.architecture.ToJson()) {
    ThrowFileError(path, "the checkpoint is of another architecture");
  }
  const std::string saved_optimizer = file.metadata.value("optimizer", std::string(OptimizerName(ConvNetOptimizer::kSgdMomentum)));
  if (saved_optimizer != OptimizerName(optimizer)) {
    ThrowFileError(path, "the checkpoint was trained with " + saved_optimizer + ", this run uses " +
                             std::string(OptimizerName(optimizer)));
  }
  try {
    for (const nlohmann::json& r : file.metadata.at("reports")) {
      reports.push_back({r.at("epoch").get<int>(), r.at("training_loss").get<double>(),
                         r.at("validation_loss").get<double>(), r.value("learning_rate", 0.0)});
    }
  } catch (const nlohmann::json::exception& e) {
    ThrowFileError(path, std::string("reports: ") + JsonErrorText(e));
  }
  model.parameters = ZeroParameters<float>(model.architecture);
  const std::vector<ParameterInfo> infos = DescribeParameters(model.architecture);
  BinaryReader reader(file.payload, path.string());
  for (std::size_t t = 0; t < infos.size(); ++t) reader.ReadArray<float>(infos[t].name, model.parameters.tensors[t]);
  if (optimizer == ConvNetOptimizer::kAdam) {
    state.adam.first_moment = ZeroParameters<float>(model.architecture);
    state.adam.second_moment = ZeroParameters<float>(model.architecture);
    for (std::size_t t = 0; t < infos.size(); ++t)
      reader.ReadArray<float>(infos[t].name + " first moment", state.adam.first_moment.tensors[t]);
    for (std::size_t t = 0; t < infos.size(); ++t)
      reader.ReadArray<float>(infos[t].name + " second moment", state.adam.second_moment.tensors[t]);
    state.adam.steps = file.metadata.value("adam_steps", std::int64_t{0});
  } else {
    state.velocity = ZeroParameters<float>(model.architecture);
    for (std::size_t t = 0; t < infos.size(); ++t)
      reader.ReadArray<float>(infos[t].name + " momentum", state.velocity.tensors[t]);
  }
  best = NetworkParameters<float>();
  if (file.metadata.value("best_weights", false)) {
    best = ZeroParameters<float>(model.architecture);
    for (std::size_t t = 0; t < infos.size(); ++t) reader.ReadArray<float>(infos[t].name + " best", best.tensors[t]);
  }
  reader.ExpectEnd();
}

}  // namespace

nlohmann::json ReportsToJson(const std::vector<EpochReport>& reports) {
  nlohmann::json json = nlohmann::json::array();
  for (const EpochReport& r : reports) {
    json.push_back({{"epoch", r.epoch},
                    {"training_loss", r.training_loss},
                    {"validation_loss", r.validation_loss},
                    {"learning_rate", r.learning_rate}});
  }
  return json;
}

void TrainConvNetOptions::Check() const {
  CheckInput(epochs >= 1, "TrainConvNetOptions", "epochs must be >= 1");
  CheckInput(batch >= 1, "TrainConvNetOptions", "batch must be >= 1");
  CheckInput(std::isfinite(heatmap_sigma) && heatmap_sigma > 0, "TrainConvNetOptions", "heatmap_sigma must be > 0");
  CheckInput(dropout >= 0 && dropout < 1, "TrainConvNetOptions", "dropout must be in [0, 1)");
  CheckInput(early_stopping_patience >= 0, "TrainConvNetOptions", "early_stopping_patience must be >= 0");
  CheckInput(prefetch_batches >= 1, "TrainConvNetOptions", "prefetch_batches must be >= 1");
  if (optimizer == ConvNetOptimizer::kAdam) {
    adam.Check();
  } else {
    sgd.Check();
  }
  learning_rate_schedule.Check();
  augmentation.Check();
  parallel.Check();
}

nlohmann::json TrainConvNetOptions::ToJson() const {
  return {{"epochs", epochs},
          {"batch", batch},
          {"optimizer", OptimizerName(optimizer)},
          {optimizer == ConvNetOptimizer::kAdam ? "adam" : "sgd", optimizer == ConvNetOptimizer::kAdam ? adam.ToJson() : sgd.ToJson()},
          {"learning_rate_schedule", learning_rate_schedule.ToJson()},
          {"augment", augment},
          {"augmentation", augmentation.ToJson()},
          {"heatmap_sigma", heatmap_sigma},
          {"dropout", dropout},
          {"seed", seed},
          {"early_stopping_patience", early_stopping_patience},
          {"keep_best_weights", keep_best_weights}};
}

int BestEpoch(const std::vector<EpochReport>& reports) {
  int best = 0;
  double least = 0;
  for (const EpochReport& r : reports) {
    if (best == 0 || r.validation_loss < least) {
      best = r.epoch;
      least = r.validation_loss;
    }
  }
  return best;
}

std::vector<EpochReport> TrainConvNet(ConvNetModel& model, const std::vector<CropSample>& training,
                                      const std::vector<CropSample>& validation, const TrainConvNetOptions& options,
                                      const ProgressCallback& progress, const EpochCallback& on_epoch) {
  options.Check();
  model.architecture.Check();
  model.preprocessing.Check();
  const NetworkArchitecture& arch = model.architecture;
  CheckInput(static_cast<int>(arch.banks.size()) == model.preprocessing.levels, "train-convnet",
             "the architecture needs one bank per pyramid level");
  for (std::size_t b = 0; b < arch.banks.size(); ++b) {
    CheckInput(arch.banks[b].input_size == model.preprocessing.input_size >> b, "train-convnet",
               "bank " + std::to_string(b) + " takes " + std::to_string(arch.banks[b].input_size) +
                   " px but pyramid level " + std::to_string(b) + " is " +
                   std::to_string(model.preprocessing.input_size >> b) + " px");
  }
  CheckInput(static_cast<int>(training.size()) >= options.batch, "train-convnet",
             "needs at least one batch (" + std::to_string(options.batch) + ") of training samples");
  CheckSamples(training, model, "training");
  CheckSamples(validation, model, "validation");

  const std::vector<ParameterInfo> infos = DescribeParameters(arch);
  OptimizerState state;
  if (options.optimizer == ConvNetOptimizer::kSgdMomentum) state.velocity = ZeroParameters<float>(arch);
  NetworkParameters<float> gradients = ZeroParameters<float>(arch);
  std::vector<EpochReport> reports;
  // The weights of the epoch of least validation loss, kept when asked for and there is validation.
  const bool keep_best = options.keep_best_weights && !validation.empty();
  NetworkParameters<float> best;
  if (!options.checkpoint.empty() && std::filesystem::exists(options.checkpoint)) {
    ReadCheckpoint(options.checkpoint, model, options.optimizer, state, reports, best);
    CheckInput(!keep_best || reports.empty() || !best.tensors.empty(), options.checkpoint.string(),
               "the checkpoint holds no best weights but this run keeps them (run it again without the checkpoint)");
  } else if (model.parameters.tensors.empty()) {
    model.parameters = InitializeParameters<float>(arch, options.seed);
  }
  CheckInput(model.parameters.tensors.size() == infos.size(), "train-convnet",
             "the parameters do not match the architecture");

  NetworkPass<float> pass(arch, options.batch);
  const std::int64_t batches = static_cast<std::int64_t>(training.size()) / options.batch;
  const std::int64_t outputs = options.batch * arch.OutputSize();
  std::vector<float> d_output(static_cast<std::size_t>(outputs));
  const std::int64_t total = batches * options.epochs;
  const bool early_stopping = options.early_stopping_patience > 0 && !validation.empty();
  bool stopped_early = false;
  for (int epoch = static_cast<int>(reports.size()) + 1; epoch <= options.epochs; ++epoch) {
    if (early_stopping && epoch - 1 - BestEpoch(reports) >= options.early_stopping_patience) {
      stopped_early = true;
      break;
    }
    std::vector<std::int64_t> order(training.size());
    std::iota(order.begin(), order.end(), 0);
    Rng shuffle(options.seed, kShuffleStream + static_cast<std::uint64_t>(epoch));
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[shuffle.UniformIndex(i)]);
    std::vector<double> validation_losses;
    for (const EpochReport& r : reports) validation_losses.push_back(r.validation_loss);
    const bool adam = options.optimizer == ConvNetOptimizer::kAdam;
    const double first_rate = adam ? options.adam.learning_rate : options.sgd.learning_rate;
    // Plateaus need validation; the cosine's and the steps' rates are functions of the epoch alone.
    const double rate = ScheduledLearningRate(
        first_rate, validation.empty() ? ValidationFree(options.learning_rate_schedule) : options.learning_rate_schedule,
        validation_losses);
    SgdOptions sgd = options.sgd;
    sgd.learning_rate = rate;
    AdamOptions adam_options = options.adam;
    adam_options.learning_rate = rate;
    double loss_sum = 0;
    {
      BatchProducer producer(
          [&](std::int64_t b) {
            return MakeBatch(training, order, b * options.batch, options.batch, model, options, options.augment, epoch);
          },
          batches, options.prefetch_batches);
      for (std::int64_t b = 0; b < batches; ++b) {
        const Batch batch = producer.Next();
        if (options.dropout > 0) {
          Rng dropout_rng(options.seed, DropoutStream(epoch, b));
          pass.SetDropout(options.dropout, dropout_rng);
        }
        const float* y = pass.Forward(model.parameters, Pointers(batch), options.parallel);
        loss_sum += BatchLoss(batch, outputs, y, d_output.data());
        pass.Backward(model.parameters, d_output.data(), gradients, options.parallel);
        if (adam) {
          AdamStep(adam_options, infos, gradients, state.adam, model.parameters, options.parallel);
        } else {
          SgdMomentumStep(sgd, infos, gradients, state.velocity, model.parameters, options.parallel);
        }
        if (progress) progress((epoch - 1) * batches + b + 1, total);
      }
    }
    pass.ClearDropout();  // validation sees the whole network
    reports.push_back({epoch, loss_sum / static_cast<double>(batches), ValidationLoss(model, validation, pass, options),
                       rate});
    if (keep_best && BestEpoch(reports) == epoch) best = model.parameters;
    if (!options.checkpoint.empty()) WriteCheckpoint(options.checkpoint, model, options.optimizer, state, reports, best);
    if (on_epoch) on_epoch(reports, keep_best ? best : model.parameters);
  }
  if (keep_best && !best.tensors.empty()) model.parameters = best;
  model.training = options.ToJson();
  model.training["reports"] = ReportsToJson(reports);
  model.training["best_epoch"] = validation.empty() ? 0 : BestEpoch(reports);
  model.training["stopped_early"] = stopped_early;
  return reports;
}

}  // namespace handpose
