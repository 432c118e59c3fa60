#include "handpose/convnet/training_curve.h"

#include <algorithm>
#include <cmath>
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
constexpr int kMargin = 70;

}  // namespace

void WriteTrainingCurveCsv(const std::filesystem::path& path, const std::vector<EpochReport>& reports) {
  std::ostringstream out;
  out.precision(9);
  out << "epoch,training_mse,validation_mse,learning_rate\n";
  for (const EpochReport& r : reports) {
    out << r.epoch << ',' << r.training_loss << ',' << r.validation_loss << ',' << r.learning_rate << '\n';
  }
  WriteFileAtomically(path, out.str());
}

void WriteTrainingCurvePlot(const std::filesystem::path& path, const std::vector<EpochReport>& reports) {
  CheckInput(!reports.empty(), "training curve", "no epochs to plot");
  const bool has_validation = std::any_of(reports.begin(), reports.end(), [](const EpochReport& r) {
    return r.validation_loss > 0;
  });
  double low = 1e300, high = 0;
  for (const EpochReport& r : reports) {
    for (double loss : {r.training_loss, r.validation_loss}) {
      if (loss > 0 && std::isfinite(loss)) low = std::min(low, loss), high = std::max(high, loss);
    }
  }
  CheckInput(high > 0, "training curve", "no positive losses to plot");
  // Whole decades around the range, at least one.
  const double log_low = std::floor(std::log10(low)), log_high = std::max(std::ceil(std::log10(high)), log_low + 1);
  const int last_epoch = std::max(reports.back().epoch, 2);
  const auto to_pixel = [&](double epoch, double loss) {
    const double y = (std::log10(loss) - log_low) / (log_high - log_low);
    return cv::Point(kMargin + static_cast<int>((epoch - 1) / (last_epoch - 1) * (kPlotWidth - 2 * kMargin)),
                     kPlotHeight - kMargin - static_cast<int>(y * (kPlotHeight - 2 * kMargin)));
  };
  cv::Mat plot(kPlotHeight, kPlotWidth, CV_8UC3, cv::Scalar::all(255));
  const cv::Scalar black = cv::Scalar::all(0), grey = cv::Scalar::all(210);
  for (int decade = static_cast<int>(log_low); decade <= static_cast<int>(log_high); ++decade) {
    const double loss = std::pow(10.0, decade);
    cv::line(plot, to_pixel(1, loss), to_pixel(last_epoch, loss), grey);
    char label[32];
    std::snprintf(label, sizeof(label), "1e%d", decade);
    cv::putText(plot, label, to_pixel(1, loss) + cv::Point(-50, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, black);
  }
  cv::line(plot, to_pixel(1, std::pow(10.0, log_low)), to_pixel(last_epoch, std::pow(10.0, log_low)), black);
  cv::line(plot, to_pixel(1, std::pow(10.0, log_low)), to_pixel(1, std::pow(10.0, log_high)), black);
  const int step = std::max(1, last_epoch / 10);
  for (int e = 1; e <= last_epoch; e += step) {
    cv::putText(plot, std::to_string(e), to_pixel(e, std::pow(10.0, log_low)) + cv::Point(-6, 20),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black);
  }
  cv::putText(plot, "epoch", cv::Point(kPlotWidth / 2 - 20, kPlotHeight - 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, black);
  cv::putText(plot, "heat-map MSE (log scale)", cv::Point(10, 25), cv::FONT_HERSHEY_SIMPLEX, 0.5, black);
  const cv::Scalar training_colour(178, 114, 0), validation_colour(0, 94, 213);
  const auto draw = [&](bool validation, const cv::Scalar& colour) {
    cv::Point last(-1, -1);
    for (const EpochReport& r : reports) {
      const double loss = validation ? r.validation_loss : r.training_loss;
      if (!(loss > 0) || !std::isfinite(loss)) continue;
      const cv::Point point = to_pixel(r.epoch, loss);
      if (last.x >= 0) cv::line(plot, last, point, colour, 2, cv::LINE_AA);
      cv::circle(plot, point, 3, colour, cv::FILLED);
      last = point;
    }
  };
  draw(false, training_colour);
  cv::putText(plot, "training", cv::Point(kPlotWidth - 170, 40), cv::FONT_HERSHEY_SIMPLEX, 0.5, training_colour);
  if (has_validation) {
    draw(true, validation_colour);
    const int best = BestEpoch(reports);
    const EpochReport& r = reports[static_cast<std::size_t>(best - reports.front().epoch)];
    cv::circle(plot, to_pixel(best, r.validation_loss), 7, validation_colour, 2, cv::LINE_AA);
    cv::putText(plot, "validation (o best)", cv::Point(kPlotWidth - 170, 60), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                validation_colour);
  }
  cv::Mat rgb;
  cv::cvtColor(plot, rgb, cv::COLOR_BGR2RGB);
  WritePng(path, rgb);
}

}  // namespace handpose
