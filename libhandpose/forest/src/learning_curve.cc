#include "handpose/forest/learning_curve.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/png_io.h"

namespace handpose {
namespace {

constexpr int kPlotWidth = 720;
constexpr int kPlotHeight = 480;
constexpr int kMargin = 60;

}  // namespace

std::vector<LearningCurvePoint> MeasureLearningCurve(const DecisionForest& forest, const std::vector<ForestTrainingImage>& images,
                                                     std::vector<int> heights) {
  CheckInput(!forest.trees().empty(), "learning curve", "the forest has no trees");
  CheckInput(!images.empty(), "learning curve", "no validation images");
  int forest_height = 0;
  for (const DecisionTree& tree : forest.trees()) forest_height = std::max(forest_height, tree.Height());
  heights.erase(std::remove_if(heights.begin(), heights.end(), [&](int h) { return h <= 0 || h >= forest_height; }), heights.end());
  heights.push_back(forest_height);
  std::sort(heights.begin(), heights.end());
  heights.erase(std::unique(heights.begin(), heights.end()), heights.end());
  std::vector<LearningCurvePoint> curve;
  for (std::size_t t = 1; t <= forest.trees().size(); ++t) {
    const DecisionForest first(std::vector<DecisionTree>(forest.trees().begin(), forest.trees().begin() + static_cast<std::ptrdiff_t>(t)));
    for (int height : heights) {
      ForestInferenceOptions options;
      options.max_height = height;
      options.early_exit_trees = 0;  // the curve is of the forest itself, whatever the default
      SegmentationErrors errors;
      for (const ForestTrainingImage& image : images) {
        errors.Add(CompareMasks(first.HandProbability(image.depth, options) > 0.5, image.mask, image.depth));
      }
      curve.push_back({static_cast<int>(t), height, errors.ErrorRatio(), errors.FalsePositiveShare(), errors.FalseNegativeShare()});
    }
  }
  return curve;
}

nlohmann::json LearningCurveToJson(const std::vector<LearningCurvePoint>& curve) {
  nlohmann::json json = nlohmann::json::array();
  for (const LearningCurvePoint& p : curve) {
    json.push_back({{"trees", p.trees}, {"height", p.height}, {"error_ratio", p.error_ratio},
                    {"false_positive_share", p.false_positive_share}, {"false_negative_share", p.false_negative_share}});
  }
  return json;
}

void WriteLearningCurveCsv(const std::filesystem::path& path, const std::vector<LearningCurvePoint>& curve) {
  std::ostringstream out;
  out << "trees,height,error_ratio,false_positive_share,false_negative_share\n";
  for (const LearningCurvePoint& p : curve) {
    out << p.trees << ',' << p.height << ',' << p.error_ratio << ',' << p.false_positive_share << ',' << p.false_negative_share << '\n';
  }
  WriteFileAtomically(path, out.str());
}

void WriteLearningCurvePlot(const std::filesystem::path& path, const std::vector<LearningCurvePoint>& curve) {
  CheckInput(!curve.empty(), "learning curve", "nothing to plot");
  int max_height = 1, max_trees = 1;
  double max_error = 1e-6;
  for (const LearningCurvePoint& p : curve) {
    max_height = std::max(max_height, p.height);
    max_trees = std::max(max_trees, p.trees);
    max_error = std::max(max_error, p.error_ratio);
  }
  max_error *= 1.1;
  cv::Mat plot(kPlotHeight, kPlotWidth, CV_8UC3, cv::Scalar::all(255));
  const auto to_pixel = [&](double height, double error) {
    return cv::Point(kMargin + static_cast<int>(height / max_height * (kPlotWidth - 2 * kMargin)),
                     kPlotHeight - kMargin - static_cast<int>(error / max_error * (kPlotHeight - 2 * kMargin)));
  };
  cv::line(plot, to_pixel(0, 0), to_pixel(max_height, 0), cv::Scalar::all(0));
  cv::line(plot, to_pixel(0, 0), to_pixel(0, max_error), cv::Scalar::all(0));
  for (int h = 0; h <= max_height; h += 5) {
    cv::putText(plot, std::to_string(h), to_pixel(h, 0) + cv::Point(-8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar::all(0));
  }
  for (int k = 0; k <= 4; ++k) {
    char label[32];
    std::snprintf(label, sizeof(label), "%.2f", max_error * k / 4);
    cv::putText(plot, label, to_pixel(0, max_error * k / 4) + cv::Point(-55, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar::all(0));
  }
  cv::putText(plot, "tree height", cv::Point(kPlotWidth / 2 - 40, kPlotHeight - 15), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar::all(0));
  cv::putText(plot, "held-out error ratio", cv::Point(10, 25), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar::all(0));
  const cv::Scalar colours[] = {{178, 114, 0}, {0, 94, 213}, {115, 158, 0}, {167, 121, 204}, {0, 0, 0}};
  for (int t = 1; t <= max_trees; ++t) {
    const cv::Scalar colour = colours[(t - 1) % 5];
    cv::Point last(-1, -1);
    for (const LearningCurvePoint& p : curve) {
      if (p.trees != t) continue;
      const cv::Point point = to_pixel(p.height, p.error_ratio);
      if (last.x >= 0) cv::line(plot, last, point, colour, 2, cv::LINE_AA);
      cv::circle(plot, point, 3, colour, cv::FILLED);
      last = point;
    }
    cv::putText(plot, std::to_string(t) + (t == 1 ? " tree" : " trees"), cv::Point(kPlotWidth - 140, 40 + 20 * t),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, colour);
  }
  cv::Mat rgb;
  cv::cvtColor(plot, rgb, cv::COLOR_BGR2RGB);
  WritePng(path, rgb);
}

}  // namespace handpose
