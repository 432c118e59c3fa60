// Hand masks for a whole RGB-D capture folder from its colour frames (label_hand_from_color.h): every
// rgb_<k>_<f>.png of one camera with its depth_<k>_<f>.png (docs/formats.md, dataset layout) becomes
// mask_<k>_<f>.png, written atomically. Frames whose mask is already there are kept (resume), so an
// interrupted run continues where it stopped.
#pragma once

#include <filesystem>
#include <vector>

#include "handpose/core/progress.h"
#include "handpose/forest/label_hand_from_color.h"

namespace handpose {

struct ColorLabelFrame {
  int frame = 0;        // the frame number of the file names (from 1)
  int hand_pixels = 0;  // pixels labelled hand
  bool resumed = false; // the mask was there already and was kept
};

struct ColorLabelReport {
  std::vector<ColorLabelFrame> frames;  // in frame order
  int labelled = 0;                     // masks written by this run
  int resumed = 0;                      // masks kept from an earlier run
};

// Labels camera `camera`'s frames of folder `data` into folder `out` (created if missing; may be
// `data`). Throws Error naming the file when the folder holds no colour frame of that camera, a depth
// frame is missing, or a file is damaged or of another size.
ColorLabelReport LabelDatasetFromColor(const std::filesystem::path& data, const std::filesystem::path& out, int camera,
                                       const HandLabelOptions& options = {}, const ProgressCallback& progress = {});

}  // namespace handpose
