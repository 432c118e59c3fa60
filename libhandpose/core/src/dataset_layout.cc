#include "handpose/core/dataset_layout.h"

#include <cstdio>

#include "handpose/core/error.h"

namespace handpose {

std::string DatasetFrameFileName(FrameKind kind, int camera, int frame) {
  CheckInput(camera >= 1 && frame >= 1, "DatasetFrameFileName", "cameras and frames are numbered from 1");
  const char* prefix = "depth";
  switch (kind) {
    case FrameKind::kDepth: prefix = "depth"; break;
    case FrameKind::kRgb: prefix = "rgb"; break;
    case FrameKind::kSynthDepth: prefix = "synthdepth"; break;
    case FrameKind::kMask: prefix = "mask"; break;
  }
  char name[64];
  std::snprintf(name, sizeof(name), "%s_%d_%07d.png", prefix, camera, frame);
  return name;
}

}  // namespace handpose
