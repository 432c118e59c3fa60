// The training images of a forest, held in memory or — when their raw size exceeds a memory budget —
// paged from a cache file, so that a training set larger than RAM can be trained on.
//
// The frames are decoded one at a time and written, raw, to a cache file that is unlinked as soon as
// it is made (nothing is left behind, even after a crash or a SIGKILL while it is written), then mapped
// into memory read-only. The images'
// cv::Mat headers point into the mapping, so the trainer reads them like loaded images while the
// operating system pages them in and drops them again as memory requires. The trainer reads a node's
// pixels in blocks of a few images (train_forest.h), so the pages it needs at one time are few, and
// its own memory is the sampled pixels (about 20 bytes each). Both forms give the same forest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "handpose/forest/train_forest.h"

namespace handpose {

struct ForestTrainingSetOptions {
  // Raw bytes (3 per pixel: depth and mask) up to which the images are loaded into memory; a larger
  // set is paged from a cache file, and the training's working memory is fitted to it. 0: half the
  // physical memory. A negative value always pages, with half the physical memory as the budget.
  std::int64_t memory_budget_bytes = 0;
  // Folder of the cache file; it needs the set's raw size free, on a disk (a tmpfs folder would hold
  // the cache in memory after all). Empty: the system's temporary folder.
  std::filesystem::path cache_directory;
  // Millimetres per depth unit of the datasets' depth PNGs.
  double depth_unit_mm = 1.0;

  void Check() const;
};

class ForestTrainingSet {
 public:
  // Every (depth, mask) pair of the folders (synth's layout), folder by folder.
  static ForestTrainingSet Load(const std::vector<std::filesystem::path>& folders, const ForestTrainingSetOptions& options);

  ForestTrainingSet() = default;
  ForestTrainingSet(ForestTrainingSet&& other) noexcept;
  ForestTrainingSet& operator=(ForestTrainingSet&& other) noexcept;
  ForestTrainingSet(const ForestTrainingSet&) = delete;
  ForestTrainingSet& operator=(const ForestTrainingSet&) = delete;
  ~ForestTrainingSet();

  const std::vector<ForestTrainingImage>& images() const { return images_; }
  // Whether the images are paged from a cache file rather than held in memory.
  bool is_mapped() const { return mapping_ != nullptr; }
  // Raw size of the images: 3 bytes a pixel.
  std::int64_t raw_bytes() const { return raw_bytes_; }
  // The memory budget the set was loaded with (0 or negative resolved to half the physical memory).
  std::int64_t memory_budget_bytes() const { return memory_budget_bytes_; }

  // options, with the training's working memory fitted to the budget when the set is paged: half of
  // it for the images a pass reads together, a quarter for the split histograms. The forest is the
  // same; only the number of passes over the cache file changes.
  ForestTrainingOptions FitToMemoryBudget(ForestTrainingOptions options) const;

 private:
  void Unmap();

  std::vector<ForestTrainingImage> images_;
  void* mapping_ = nullptr;
  std::size_t mapping_bytes_ = 0;
  std::int64_t raw_bytes_ = 0;
  std::int64_t memory_budget_bytes_ = 0;
};

}  // namespace handpose
