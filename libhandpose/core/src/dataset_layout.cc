#include "handpose/core/dataset_layout.h"

#include <cstdio>

#include "handpose/core/error.h"

namespace handpose {

std::string DatasetFrameFileName(FrameKind kind, int camera, int frame) {
  CheckInput(camera >= 1 && frame >= 1, "DatasetFrameFileName", "cameras and frames are numbered from 1");
  const char* prefix = kind == FrameKind::kDepth ? "depth" : kind == FrameKind::kRgb ? "rgb" : "synthdepth";
  char name[64];
  std::snprintf(name, sizeof(name), "%s_%d_%07d.png", prefix, camera, frame);
  return name;
}

}  // namespace handpose
