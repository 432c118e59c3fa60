// train-convnet and evaluate heatmaps on tiny synthetic datasets (synth, the small architecture).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/core/file_io.h"
#include "handpose/core/png_io.h"
#include "testing/temp_dir.h"
#include "tools/run_command.h"

namespace handpose {
namespace {

using testing::RunTool;

// One training set (16 frames, 2 users) and one held-out set (4 frames, another seed) for the suite.
class ConvNetToolTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<testing::TempDir>();
    const auto train = RunTool("synth", "--out " + (*dir_ / "train").string() + " --frames 16 --users 2 --seed 1");
    ASSERT_EQ(train.exit_code, 0) << train.stderr_text;
    const auto val = RunTool("synth", "--out " + (*dir_ / "val").string() + " --frames 4 --seed 2");
    ASSERT_EQ(val.exit_code, 0) << val.stderr_text;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }
  static std::string Train(const std::string& out, int epochs, const std::string& extra = "") {
    return "--data " + Path("train") + " --val " + Path("val") + " --out " + Path(out) +
           " --arch small --batch 4 --seed 3 --epochs " + std::to_string(epochs) + " " + extra;
  }

  static std::unique_ptr<testing::TempDir> dir_;
};

std::unique_ptr<testing::TempDir> ConvNetToolTest::dir_;

TEST_F(ConvNetToolTest, TrainsWritesTheCurveAndResumes) {
  const auto result = RunTool("train-convnet", Train("a.bin", 2, "--report " + Path("a.json") + " --curve " +
                                                                     Path("a.csv") + " --curve-plot " + Path("a.png")));
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("training on 16 crops, validating on 4"), std::string::npos) << result.stdout_text;
  EXPECT_NE(result.stdout_text.find("epoch   2: training MSE"), std::string::npos) << result.stdout_text;
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(Path("a.json")));
  EXPECT_EQ(report.at("reports").size(), 2u);
  EXPECT_FALSE(report.at("resumed").get<bool>());
  ASSERT_EQ(report.at("validation").size(), 1u);
  EXPECT_GT(report.at("validation")[0].at("mean_uv_error_px").get<double>(), 0);
  const std::string csv = ReadFileText(Path("a.csv"));
  EXPECT_EQ(csv.rfind("epoch,training_mse,validation_mse,learning_rate\n1,", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_GT(std::filesystem::file_size(Path("a.png")), 1000u);
  EXPECT_TRUE(std::filesystem::exists(Path("a.bin.ckpt")));

  // Resumed to 3 epochs, it ends where a run of 3 from scratch ends.
  const auto resumed = RunTool("train-convnet", Train("a.bin", 3, "--report " + Path("a.json")));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.stderr_text;
  EXPECT_NE(resumed.stdout_text.find("resuming from"), std::string::npos);
  const nlohmann::json resumed_report = nlohmann::json::parse(ReadFileText(Path("a.json")));
  EXPECT_TRUE(resumed_report.at("resumed").get<bool>());
  EXPECT_EQ(resumed_report.at("reports").size(), 3u);
  // Writing the model after every epoch leaves the run's result as it was.
  const auto fresh = RunTool("train-convnet", Train("b.bin", 3, "--save-every-epoch --curve " + Path("b.csv")));
  ASSERT_EQ(fresh.exit_code, 0) << fresh.stderr_text;
  EXPECT_EQ(std::count(fresh.stdout_text.begin(), fresh.stdout_text.end(), '\n'), 6) << fresh.stdout_text << "a line an epoch";
  const ConvNetModel a = ReadConvNetFile(Path("a.bin")), b = ReadConvNetFile(Path("b.bin"));
  EXPECT_EQ(a.parameters.tensors, b.parameters.tensors);
  EXPECT_EQ(a.architecture.heatmaps, 14) << "the small network, resized to the 14 keypoints";

  // evaluate heatmaps: the table and the report.
  const auto evaluation =
      RunTool("evaluate", "heatmaps --convnet " + Path("a.bin") + " --data " + Path("val") + " --report " + Path("e.json"));
  ASSERT_EQ(evaluation.exit_code, 0) << evaluation.stderr_text;
  EXPECT_NE(evaluation.stdout_text.find("tips"), std::string::npos) << evaluation.stdout_text;
  const nlohmann::json e = nlohmann::json::parse(ReadFileText(Path("e.json")));
  EXPECT_EQ(e.at("views"), 4);
  EXPECT_EQ(e.at("feature_types").size(), 4u);
  EXPECT_EQ(e.at("mean_uv_error_px"), resumed_report.at("validation")[0].at("mean_uv_error_px"))
      << "train-convnet's validation figure is evaluate's";
  // Every view's palm facing, the views grouped by it, and the share of failed views (over 2 px).
  ASSERT_EQ(e.at("view_palm_facing").size(), 4u);
  int failed = 0, front_or_side = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const double facing = e.at("view_palm_facing")[i].get<double>();
    EXPECT_GT(facing, -0.3) << "synth's default orientations stop 1.4 rad from the palm facing the camera";
    front_or_side += facing > -0.3 ? 1 : 0;
    failed += e.at("view_errors_px")[i].get<double>() > 2.0 ? 1 : 0;
    // Each keypoint's own error, whose mean is the view's.
    const std::vector<double> keypoint_errors = e.at("view_keypoint_errors_px")[i].get<std::vector<double>>();
    ASSERT_EQ(keypoint_errors.size(), e.at("keypoints").size());
    double sum = 0;
    for (const double error : keypoint_errors) sum += error;
    EXPECT_NEAR(sum / static_cast<double>(keypoint_errors.size()), e.at("view_errors_px")[i].get<double>(), 1e-9);
  }
  int grouped = 0;
  for (const auto& group : e.at("facing_groups")) {
    EXPECT_NE(group.at("name"), "back");
    grouped += group.at("views").get<int>();
  }
  EXPECT_EQ(grouped, front_or_side);
  EXPECT_DOUBLE_EQ(e.at("failed_view_share").get<double>(), failed / 4.0);
  EXPECT_NE(evaluation.stdout_text.find("by the palm's facing"), std::string::npos) << evaluation.stdout_text;
  const auto bf16 = RunTool("evaluate", "heatmaps --precision bf16 --convnet " + Path("a.bin") + " --data " + Path("val"));
  EXPECT_EQ(bf16.exit_code, 0) << bf16.stderr_text;
  const auto int8 = RunTool("evaluate", "heatmaps --precision int8 --convnet " + Path("a.bin") + " --data " + Path("val"));
  EXPECT_EQ(int8.exit_code, 0) << int8.stderr_text;
  EXPECT_NE(int8.stdout_text.find("int8 weights"), std::string::npos) << int8.stdout_text;
  const auto fp16 = RunTool("evaluate", "heatmaps --precision fp16 --convnet " + Path("a.bin") + " --data " + Path("val"));
  EXPECT_NE(fp16.exit_code, 0);

  // --worst-views: pictures of the worst views, worst first, named by rank, view and error.
  const auto worst = RunTool("evaluate", "heatmaps --convnet " + Path("a.bin") + " --data " + Path("val") +
                                             " --worst-views " + Path("worst") + " --worst-count 3");
  ASSERT_EQ(worst.exit_code, 0) << worst.stderr_text;
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(Path("worst"))) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), 3u);
  std::vector<double> errors;
  for (const std::string& name : names) errors.push_back(std::stod(name.substr(name.rfind('_') + 1)));
  EXPECT_EQ(names[0].rfind("001_camera1_frame", 0), 0u) << names[0];
  EXPECT_GE(errors[0], errors[1]);
  EXPECT_GE(errors[1], errors[2]);
  const std::vector<double> views = e.at("view_errors_px").get<std::vector<double>>();
  EXPECT_NEAR(errors[0], *std::max_element(views.begin(), views.end()), 0.006) << "the first picture is the worst view";
  const cv::Mat picture = ReadPng(Path("worst") + "/" + names[0]);
  EXPECT_EQ(picture.type(), CV_8UC3);
  EXPECT_EQ(picture.rows, 4 * a.preprocessing.input_size);
}

TEST_F(ConvNetToolTest, InitStartsFromAnotherModelsWeights) {
  const auto first = RunTool("train-convnet", Train("c.bin", 2, "--report " + Path("c.json")));
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  const double first_loss = nlohmann::json::parse(ReadFileText(Path("c.json"))).at("reports")[1].at("validation_loss");
  // With a vanishing step, one more epoch from c.bin's weights leaves them (and the loss) as they were.
  const auto next = RunTool("train-convnet", Train("d.bin", 1, "--learning-rate 1e-12 --init " + Path("c.bin") +
                                                                   " --report " + Path("d.json")));
  ASSERT_EQ(next.exit_code, 0) << next.stderr_text;
  const double next_loss = nlohmann::json::parse(ReadFileText(Path("d.json"))).at("reports")[0].at("validation_loss");
  EXPECT_NEAR(next_loss, first_loss, 1e-6 * first_loss);
  EXPECT_EQ(ReadConvNetFile(Path("d.bin")).training.at("initialised_from"), Path("c.bin"));
  const auto cold = RunTool("train-convnet", Train("e.bin", 1, "--learning-rate 1e-12 --report " + Path("e.json")));
  ASSERT_EQ(cold.exit_code, 0) << cold.stderr_text;
  const double cold_loss = nlohmann::json::parse(ReadFileText(Path("e.json"))).at("reports")[0].at("validation_loss");
  EXPECT_GT(std::abs(cold_loss - first_loss), 100 * std::abs(next_loss - first_loss)) << "a cold start is elsewhere";

  const auto other = RunTool("train-convnet", "--data " + Path("train") + " --val " + Path("val") + " --out " +
                                                  Path("f.bin") + " --arch paper --init " + Path("c.bin"));
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.stderr_text.find("c.bin: its architecture is not the one asked for"), std::string::npos)
      << other.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(Path("f.bin")));
}

TEST_F(ConvNetToolTest, StepsTheRateAfterTheListedEpochs) {
  const auto run = RunTool("train-convnet", Train("s.bin", 3, "--learning-rate 0.1 --lr-step-epochs 1,2 "
                                                              "--lr-step-factor 0.5 --curve " + Path("s.csv")));
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  std::istringstream csv(ReadFileText(Path("s.csv")));
  std::string line;
  std::getline(csv, line);  // the header
  std::vector<double> rates;
  while (std::getline(csv, line)) rates.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  ASSERT_EQ(rates.size(), 3u);
  EXPECT_DOUBLE_EQ(rates[0], 0.1);
  EXPECT_DOUBLE_EQ(rates[1], 0.05);
  EXPECT_DOUBLE_EQ(rates[2], 0.025);
}

TEST_F(ConvNetToolTest, TrainsANetworkWithAConvolutionalHeadThatEvaluateRuns) {
  const auto run = RunTool("train-convnet", "--data " + Path("train") + " --val " + Path("val") + " --out " +
                                                Path("h.bin") + " --arch small-head --batch 4 --seed 3 --epochs 1");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const ConvNetModel model = ReadConvNetFile(Path("h.bin"));
  EXPECT_EQ(model.architecture.head_sizes, (std::vector<int>{5, 14}));  // one output a NYU keypoint
  EXPECT_EQ(model.parameters.tensors.size(), DescribeParameters(model.architecture).size());
  const auto evaluated =
      RunTool("evaluate", "heatmaps --convnet " + Path("h.bin") + " --data " + Path("val") + " --report " + Path("h.json"));
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.stderr_text;
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(Path("h.json")));
  EXPECT_GT(report.at("mean_uv_error_px").get<double>(), 0);
  EXPECT_EQ(report.at("heatmap_size").get<int>(), 6);
}

TEST_F(ConvNetToolTest, EvaluatesAnEnsembleOfNetworksThatReadTheSameCrops) {
  for (const auto& [name, arch, seed] : {std::tuple{"s3.bin", "small", 3}, {"s4.bin", "small", 4}, {"h.bin", "small-head", 3}}) {
    const auto run = RunTool("train-convnet", "--data " + Path("train") + " --val " + Path("val") + " --out " + Path(name) +
                                                  " --arch " + arch + " --batch 4 --epochs 1 --seed " + std::to_string(seed));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  }
  const auto error_of = [&](const std::string& convnets, const std::string& report) {
    const auto run = RunTool("evaluate", "heatmaps " + convnets + " --data " + Path("val") + " --report " + Path(report));
    EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
    return nlohmann::json::parse(ReadFileText(Path(report)));
  };
  const nlohmann::json first = error_of("--convnet " + Path("s3.bin"), "s3.json");
  const nlohmann::json second = error_of("--convnet " + Path("s4.bin"), "s4.json");
  const nlohmann::json both = error_of("--convnet " + Path("s3.bin") + " --convnet " + Path("s4.bin"), "both.json");
  EXPECT_EQ(both.at("convnet"), nlohmann::json({Path("s3.bin"), Path("s4.bin")}));
  EXPECT_EQ(first.at("convnet"), Path("s3.bin"));
  // The mean maps are neither member's: their peaks, hence the error, differ from both.
  const double ensemble_error = both.at("mean_uv_error_px").get<double>();
  EXPECT_NE(ensemble_error, first.at("mean_uv_error_px").get<double>());
  EXPECT_NE(ensemble_error, second.at("mean_uv_error_px").get<double>());
  // A member with other heat maps (small-head: 6 x 6, small: 4 x 4) is one clear error.
  const auto mismatch =
      RunTool("evaluate", "heatmaps --convnet " + Path("s3.bin") + " --convnet " + Path("h.bin") + " --data " + Path("val"));
  EXPECT_NE(mismatch.exit_code, 0);
  EXPECT_NE(mismatch.stderr_text.find("ensemble member 2"), std::string::npos) << mismatch.stderr_text;
}

TEST_F(ConvNetToolTest, TrainsAKeypointRefinerOnCropsAroundOneKeypoint) {
  const auto run = RunTool("train-convnet", "--data " + Path("train") + " --val " + Path("val") + " --out " +
                                                Path("r.bin") + " --arch refiner --center keypoint --crop-side 96" +
                                                " --max-shift 4 --batch 4 --seed 3 --epochs 1 --report " + Path("r.json"));
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const ConvNetModel refiner = ReadConvNetFile(Path("r.bin"));
  EXPECT_EQ(refiner.preprocessing.crop_side_mm, 96);
  EXPECT_EQ(refiner.preprocessing.input_size, 48);
  EXPECT_EQ(refiner.preprocessing.levels, 2);
  EXPECT_EQ(refiner.architecture.heatmap_size, 12);
  EXPECT_EQ(refiner.training.at("augmentation").at("max_shift_px").get<double>(), 4);
  const nlohmann::json report = nlohmann::json::parse(ReadFileText(Path("r.json")));
  EXPECT_GT(report.at("reports")[0].at("training_loss").get<double>(), 0);
  // Starting from weights made for other crops is refused.
  const auto other = RunTool("train-convnet", Train("q.bin", 1, "--init " + Path("r.bin") + " --crop-side 120"));
  EXPECT_EQ(other.exit_code, 1);
}

TEST_F(ConvNetToolTest, BadInputsGetOneClearLine) {
  const auto missing = RunTool("train-convnet", "--data " + Path("nowhere") + " --val " + Path("val") + " --out " +
                                                    Path("x.bin") + " --arch small --epochs 1");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.stderr_text.find("nowhere: no such dataset folder"), std::string::npos) << missing.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(Path("x.bin")));
  const auto arch = RunTool("train-convnet", "--data " + Path("train") + " --val " + Path("val") + " --out " +
                                                 Path("x.bin") + " --arch huge");
  EXPECT_EQ(arch.exit_code, 1);
  EXPECT_NE(arch.stderr_text.find("huge: neither an architecture name"), std::string::npos) << arch.stderr_text;
  const auto steps = RunTool("train-convnet", Train("x.bin", 1, "--lr-step-epochs 5,3"));
  EXPECT_EQ(steps.exit_code, 1);
  EXPECT_NE(steps.stderr_text.find("step_epochs must be >= 1 and strictly increasing"), std::string::npos)
      << steps.stderr_text;
  EXPECT_EQ(steps.stdout_text.find("training on"), std::string::npos) << "checked before reading the data";
  EXPECT_FALSE(std::filesystem::exists(Path("x.bin")));
  const auto model = RunTool("evaluate", "heatmaps --convnet " + Path("train/joint_data.mat") + " --data " + Path("val"));
  EXPECT_EQ(model.exit_code, 1);
  EXPECT_NE(model.stderr_text.find("joint_data.mat: not a handpose file"), std::string::npos) << model.stderr_text;
  const auto no_model = RunTool("evaluate", "heatmaps --convnet " + Path("none.bin") + " --data " + Path("val"));
  EXPECT_EQ(no_model.exit_code, 1);
  EXPECT_NE(no_model.stderr_text.find("none.bin"), std::string::npos) << no_model.stderr_text;
  const auto no_labels = RunTool("evaluate", "heatmaps --convnet " + Path("none.bin") + " --data " + Path("nowhere"));
  EXPECT_EQ(no_labels.exit_code, 1);
}

}  // namespace
}  // namespace handpose
