#include "handpose/track/convert_sensor_depth.h"

#include <cmath>
#include <cstring>

#include "handpose/core/error.h"

namespace handpose {

void SensorDepthLayout::Check() const {
  CheckInput(width > 0 && height > 0, "SensorDepthLayout", "width and height must be positive");
  CheckInput(stride_bytes >= 2 * static_cast<std::size_t>(width) && stride_bytes % 2 == 0, "SensorDepthLayout",
             "stride_bytes must be even and hold a whole row of 16-bit pixels");
  CheckInput(std::isfinite(unit_mm) && unit_mm > 0, "SensorDepthLayout", "unit_mm must be positive");
}

void ConvertSensorDepth(const std::uint16_t* pixels, const SensorDepthLayout& layout, cv::Mat& depth) {
  layout.Check();
  CheckInput(pixels != nullptr, "ConvertSensorDepth", "no pixel buffer");
  depth.create(layout.height, layout.width, CV_16UC1);
  const std::size_t row_values = layout.stride_bytes / 2;
  const bool unit_is_mm = layout.unit_mm == 1.0;
  for (int v = 0; v < layout.height; ++v) {
    const std::uint16_t* in = pixels + static_cast<std::size_t>(v) * row_values;
    auto* out = depth.ptr<std::uint16_t>(v);
    if (unit_is_mm && !layout.mirrored) {
      std::memcpy(out, in, 2 * static_cast<std::size_t>(layout.width));
      continue;
    }
    for (int u = 0; u < layout.width; ++u) {
      const std::uint16_t count = in[layout.mirrored ? layout.width - 1 - u : u];
      const double mm = std::round(count * layout.unit_mm);
      out[u] = static_cast<std::uint16_t>(mm > 65535.0 ? 65535.0 : mm);
    }
  }
}

}  // namespace handpose
