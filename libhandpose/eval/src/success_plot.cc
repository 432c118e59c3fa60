#include "handpose/eval/success_plot.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "handpose/core/error.h"
#include "handpose/core/png_io.h"

namespace handpose {
namespace {

constexpr int kPanelWidth = 720;
constexpr int kPanelHeight = 540;
constexpr int kLeft = 70;
constexpr int kRight = 20;
constexpr int kTop = 40;
constexpr int kBottom = 60;
constexpr double kFontScale = 0.5;

// Distinct, colour-blind-friendly line colours (Okabe-Ito), BGR.
const cv::Scalar kLineColours[] = {{178, 114, 0}, {0, 94, 213}, {115, 158, 0},  {167, 121, 204},
                                   {233, 180, 86}, {66, 228, 240}, {0, 159, 230}, {0, 0, 0}};

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

cv::Mat DrawPanel(const std::vector<const NamedJointErrors*>& methods, bool millimetres) {
  cv::Mat panel(kPanelHeight, kPanelWidth, CV_8UC3, cv::Scalar::all(255));
  const double max_threshold = methods.front()->errors.success_rate.back().first;
  const int plot_width = kPanelWidth - kLeft - kRight;
  const int plot_height = kPanelHeight - kTop - kBottom;
  const auto to_pixel = [&](double threshold, double fraction) {
    return cv::Point(kLeft + static_cast<int>(threshold / max_threshold * plot_width),
                     kTop + static_cast<int>((1.0 - fraction) * plot_height));
  };
  const cv::Scalar grid(225, 225, 225);
  const cv::Scalar ink(40, 40, 40);
  for (int i = 0; i <= 10; ++i) {
    const double fraction = i / 10.0;
    cv::line(panel, to_pixel(0, fraction), to_pixel(max_threshold, fraction), grid, 1);
    cv::putText(panel, Format("%.0f%%", 100 * fraction), to_pixel(0, fraction) + cv::Point(-50, 5),
                cv::FONT_HERSHEY_SIMPLEX, kFontScale, ink, 1, cv::LINE_AA);
  }
  const double tick = max_threshold / 8;
  for (int i = 0; i <= 8; ++i) {
    const double threshold = i * tick;
    cv::line(panel, to_pixel(threshold, 0), to_pixel(threshold, 1), grid, 1);
    cv::putText(panel, Format("%.0f", threshold), to_pixel(threshold, 0) + cv::Point(-10, 20),
                cv::FONT_HERSHEY_SIMPLEX, kFontScale, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(panel, to_pixel(0, 1), to_pixel(max_threshold, 0), ink, 1);
  cv::putText(panel, millimetres ? "maximum allowed distance to ground truth (mm)" : "maximum allowed distance (px)",
              cv::Point(kLeft + plot_width / 2 - 170, kPanelHeight - 18), cv::FONT_HERSHEY_SIMPLEX, kFontScale, ink, 1,
              cv::LINE_AA);
  cv::putText(panel, "fraction of frames with all joints within distance", cv::Point(kLeft, kTop - 15),
              cv::FONT_HERSHEY_SIMPLEX, kFontScale, ink, 1, cv::LINE_AA);

  std::vector<std::string> legends;
  int legend_width = 0;
  for (const NamedJointErrors* method : methods) {
    const JointErrors& errors = method->errors;
    legends.push_back(method->name + "  (" +
                      (millimetres ? Format("%.2f mm", errors.mean_error_mm) : Format("%.2f px", errors.mean_error_px)) +
                      ")");
    int baseline = 0;
    legend_width = std::max(legend_width, cv::getTextSize(legends.back(), cv::FONT_HERSHEY_SIMPLEX, kFontScale, 1,
                                                          &baseline).width);
  }
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const cv::Scalar colour = kLineColours[m % std::size(kLineColours)];
    const auto& curve = methods[m]->errors.success_rate;
    for (std::size_t i = 1; i < curve.size(); ++i) {
      cv::line(panel, to_pixel(curve[i - 1].first, curve[i - 1].second), to_pixel(curve[i].first, curve[i].second),
               colour, 2, cv::LINE_AA);
    }
    // Legend in the lower right corner, where the curves (rising from 0) leave room.
    const cv::Point origin(kLeft + plot_width - legend_width - 45,
                           kTop + plot_height - 20 - 22 * static_cast<int>(methods.size() - 1 - m));
    cv::line(panel, origin + cv::Point(0, -5), origin + cv::Point(25, -5), colour, 2, cv::LINE_AA);
    cv::putText(panel, legends[m], origin + cv::Point(32, 0), cv::FONT_HERSHEY_SIMPLEX, kFontScale, ink, 1, cv::LINE_AA);
  }
  return panel;
}

}  // namespace

cv::Mat DrawSuccessPlot(const std::vector<NamedJointErrors>& methods) {
  CheckInput(!methods.empty(), "success plot", "no methods to plot");
  std::vector<cv::Mat> panels;
  for (const bool millimetres : {true, false}) {
    std::vector<const NamedJointErrors*> selected;
    for (const NamedJointErrors& method : methods) {
      CheckInput(!method.errors.success_rate.empty(), "success plot", method.name + " has no success-rate curve");
      if (method.errors.has_depth == millimetres) selected.push_back(&method);
    }
    if (!selected.empty()) panels.push_back(DrawPanel(selected, millimetres));
  }
  cv::Mat plot;
  cv::hconcat(panels, plot);
  return plot;
}

void WriteSuccessPlot(const std::filesystem::path& path, const std::vector<NamedJointErrors>& methods) {
  cv::Mat rgb;
  cv::cvtColor(DrawSuccessPlot(methods), rgb, cv::COLOR_BGR2RGB);
  WritePng(path, rgb);
}

}  // namespace handpose
