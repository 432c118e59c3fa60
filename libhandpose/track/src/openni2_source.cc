#include "handpose/track/openni2_source.h"

#include <OpenNI.h>

#include "handpose/core/error.h"
#include "handpose/track/convert_sensor_depth.h"

namespace handpose {
namespace {

[[noreturn]] void ThrowOpenNiError(const std::string& uri, const std::string& what) {
  throw Error("OpenNI2 " + (uri.empty() ? std::string("(first sensor)") : uri) + ": " + what + ": " +
              openni::OpenNI::getExtendedError());
}

}  // namespace

void OpenNi2SourceOptions::Check() const {}

struct OpenNi2Source::Device {
  std::string uri;
  CameraIntrinsics camera;
  bool unmirror = true;
  openni::Device device;
  openni::VideoStream stream;
  openni::VideoFrameRef frame;
  int frames_read = 0;
  int frame_count = -1;
};

OpenNi2Source::OpenNi2Source(const OpenNi2SourceOptions& options, const CameraIntrinsics& camera)
    : device_(std::make_unique<Device>()) {
  options.Check();
  camera.Check();
  device_->uri = options.uri;
  device_->camera = camera;
  device_->unmirror = options.unmirror;
  if (openni::OpenNI::initialize() != openni::STATUS_OK) ThrowOpenNiError(options.uri, "cannot initialise OpenNI2");
  const char* uri = options.uri.empty() ? openni::ANY_DEVICE : options.uri.c_str();
  if (device_->device.open(uri) != openni::STATUS_OK) {
    openni::OpenNI::shutdown();
    ThrowOpenNiError(options.uri, "cannot open the device or recording");
  }
  if (device_->stream.create(device_->device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    device_->device.close();
    openni::OpenNI::shutdown();
    ThrowOpenNiError(options.uri, "has no depth stream");
  }
  if (device_->device.isFile()) {
    openni::PlaybackControl* playback = device_->device.getPlaybackControl();
    playback->setRepeatEnabled(false);
    playback->setSpeed(-1.0f);  // as fast as read: every frame, none skipped
    device_->frame_count = playback->getNumberOfFrames(device_->stream);
  } else {
    openni::VideoMode mode = device_->stream.getVideoMode();
    mode.setResolution(camera.width, camera.height);
    mode.setPixelFormat(openni::PIXEL_FORMAT_DEPTH_1_MM);
    device_->stream.setVideoMode(mode);  // a sensor without this mode keeps its own; Next() checks the size
  }
  if (device_->stream.start() != openni::STATUS_OK) {
    device_->stream.destroy();
    device_->device.close();
    openni::OpenNI::shutdown();
    ThrowOpenNiError(options.uri, "cannot start the depth stream");
  }
}

OpenNi2Source::~OpenNi2Source() {
  device_->frame.release();
  device_->stream.stop();
  device_->stream.destroy();
  device_->device.close();
  openni::OpenNI::shutdown();
}

int OpenNi2Source::FrameCount() const { return device_->frame_count; }

std::optional<DepthFrame> OpenNi2Source::Next() {
  Device& d = *device_;
  if (d.frame_count >= 0 && d.frames_read >= d.frame_count) return std::nullopt;
  DepthFrame out;
  out.number = ++d.frames_read;
  out.name = (d.uri.empty() ? std::string("sensor") : d.uri) + "#" + std::to_string(out.number);
  if (d.stream.readFrame(&d.frame) != openni::STATUS_OK || !d.frame.isValid()) {
    if (d.frame_count >= 0) return std::nullopt;  // the recording ended early
    out.error = out.name + ": no frame: " + openni::OpenNI::getExtendedError();
    return out;
  }
  const openni::VideoMode mode = d.frame.getVideoMode();
  SensorDepthLayout layout;
  layout.width = d.frame.getWidth();
  layout.height = d.frame.getHeight();
  layout.stride_bytes = static_cast<std::size_t>(d.frame.getStrideInBytes());
  layout.mirrored = d.unmirror && d.stream.getMirroringEnabled();
  switch (mode.getPixelFormat()) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM: layout.unit_mm = 1.0; break;
    case openni::PIXEL_FORMAT_DEPTH_100_UM: layout.unit_mm = 0.1; break;
    default:
      out.error = out.name + ": the depth stream's pixel format is not DEPTH_1_MM or DEPTH_100_UM";
      return out;
  }
  if (layout.width != d.camera.width || layout.height != d.camera.height) {
    out.error = out.name + ": depth frame is " + std::to_string(layout.width) + "x" + std::to_string(layout.height) +
                ", the camera's is " + std::to_string(d.camera.width) + "x" + std::to_string(d.camera.height);
    return out;
  }
  ConvertSensorDepth(static_cast<const std::uint16_t*>(d.frame.getData()), layout, out.depth);
  return out;
}

}  // namespace handpose
