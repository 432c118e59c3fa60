#include "handpose/convnet/preprocess_options.h"

#include <cmath>

#include "handpose/core/error.h"
#include "handpose/core/json_error_text.h"

namespace handpose {

void PreprocessOptions::Check() const {
  const std::string context = "PreprocessOptions";
  CheckInput(std::isfinite(crop_side_mm) && crop_side_mm > 0, context, "crop_side_mm must be > 0");
  CheckInput(levels >= 1 && levels <= 8, context, "levels must lie in [1, 8]");
  CheckInput(input_size >= 2 && input_size <= 4096 && input_size % (1 << (levels - 1)) == 0, context,
             "input_size must lie in [2, 4096] and be divisible by 2^(levels - 1)");
  CheckInput(std::isfinite(depth_window_mm) && depth_window_mm > 0, context, "depth_window_mm must be > 0");
  CheckInput(lcn_kernel >= 1 && lcn_kernel % 2 == 1, context, "lcn_kernel must be odd and >= 1");
  CheckInput(std::isfinite(lcn_sigma) && lcn_sigma > 0, context, "lcn_sigma must be > 0");
  CheckInput(std::isfinite(lcn_epsilon) && lcn_epsilon > 0, context, "lcn_epsilon must be > 0");
}

nlohmann::json PreprocessOptions::ToJson() const {
  return {{"crop_side_mm", crop_side_mm},       {"input_size", input_size}, {"levels", levels},
          {"depth_window_mm", depth_window_mm}, {"lcn_kernel", lcn_kernel}, {"lcn_sigma", lcn_sigma},
          {"lcn_epsilon", lcn_epsilon}};
}

PreprocessOptions PreprocessOptions::FromJson(const nlohmann::json& json) {
  PreprocessOptions options;
  try {
    options.crop_side_mm = json.value("crop_side_mm", options.crop_side_mm);
    options.input_size = json.value("input_size", options.input_size);
    options.levels = json.value("levels", options.levels);
    options.depth_window_mm = json.value("depth_window_mm", options.depth_window_mm);
    options.lcn_kernel = json.value("lcn_kernel", options.lcn_kernel);
    options.lcn_sigma = json.value("lcn_sigma", options.lcn_sigma);
    options.lcn_epsilon = json.value("lcn_epsilon", options.lcn_epsilon);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("preprocessing JSON: ") + JsonErrorText(e));
  }
  options.Check();
  return options;
}

}  // namespace handpose
