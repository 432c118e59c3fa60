// Where the tracker's depth frames come from: a directory of depth PNGs, an NYU dataset directory or
// (when built with OpenNI2) a live sensor or an .oni recording. Every source yields frames in order,
// in millimetres (CV_16UC1, 0 = no reading), checked against the camera. A frame that cannot be read
// (damaged file, wrong size) is not the end of the stream: it comes back with `error` set and no
// depth, so that a tracking run records it and goes on with the next frame.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>

namespace handpose {

struct DepthFrame {
  // Frame number: the dataset's (NYU layout), else the 1-based position in the stream.
  int number = 0;
  // Where it came from (file name, or the device and its frame index), for reports and messages.
  std::string name;
  // CV_16UC1 millimetres; empty when error is set.
  cv::Mat depth;
  // One line saying why the frame could not be read; empty when it was.
  std::string error;
};

class DepthFrameSource {
 public:
  virtual ~DepthFrameSource() = default;
  // The next frame, or nullopt at the end of the stream.
  virtual std::optional<DepthFrame> Next() = 0;
  // Frames the stream holds, or -1 when unknown (a live sensor).
  virtual int FrameCount() const = 0;
};

}  // namespace handpose
