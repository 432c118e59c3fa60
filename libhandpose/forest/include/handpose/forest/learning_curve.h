// The forest's learning report, like the paper's Figure 10: the held-out error ratio (wrong pixels /
// hand pixels, raw forest output at P > 0.5) for every number of trees (the first k) and tree height
// (trees evaluated as if cut there), as a table, a CSV file and a PNG plot.
#pragma once

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "handpose/forest/decision_forest.h"
#include "handpose/forest/segmentation_dataset.h"

namespace handpose {

struct LearningCurvePoint {
  int trees = 0;
  int height = 0;
  double error_ratio = 0;
  double false_positive_share = 0;
  double false_negative_share = 0;
};

// heights: the cut heights to measure, ascending (the forest's own height is added if missing).
std::vector<LearningCurvePoint> MeasureLearningCurve(const DecisionForest& forest, const std::vector<ForestTrainingImage>& images,
                                                     std::vector<int> heights);

nlohmann::json LearningCurveToJson(const std::vector<LearningCurvePoint>& curve);
// trees,height,error_ratio,false_positive_share,false_negative_share — one line a point, atomically.
void WriteLearningCurveCsv(const std::filesystem::path& path, const std::vector<LearningCurvePoint>& curve);
// Error ratio against height, one line per tree count, as PNG, atomically.
void WriteLearningCurvePlot(const std::filesystem::path& path, const std::vector<LearningCurvePoint>& curve);

}  // namespace handpose
