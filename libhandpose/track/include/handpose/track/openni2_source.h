// Depth frames from OpenNI2 (Debian's libopenni2): a live sensor (PrimeSense, Kinect-class, Xtion) or
// an .oni recording, as the NYU dataset was captured. Built only when libopenni2 is found
// (HANDPOSE_HAVE_OPENNI2); the pixel conversion it uses is convert_sensor_depth.h. A recording plays
// once, frame by frame (no real-time skipping), so that a run over it is repeatable.
#pragma once

#include <memory>
#include <string>

#include "handpose/core/camera.h"
#include "handpose/track/depth_frame_source.h"

namespace handpose {

struct OpenNi2SourceOptions {
  // Device URI, a path to an .oni file, or empty for the first sensor found.
  std::string uri;
  // Undo the driver's left-right mirroring.
  bool unmirror = true;

  void Check() const;
};

class OpenNi2Source : public DepthFrameSource {
 public:
  // Opens the device or recording and starts its depth stream at the camera's resolution; throws
  // Error naming the URI (and OpenNI's own message) when that fails.
  OpenNi2Source(const OpenNi2SourceOptions& options, const CameraIntrinsics& camera);
  ~OpenNi2Source() override;

  std::optional<DepthFrame> Next() override;
  int FrameCount() const override;

 private:
  struct Device;
  std::unique_ptr<Device> device_;
};

}  // namespace handpose
