#include "handpose/forest/forest_training_set.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "handpose/core/error.h"
#include "handpose/forest/segmentation_dataset.h"

namespace handpose {
namespace {

// Every image starts on a page of its own, so that one image's pages are never another's.
constexpr std::size_t kPageBytes = 4096;

std::size_t RoundUpToPage(std::size_t bytes) { return (bytes + kPageBytes - 1) / kPageBytes * kPageBytes; }

std::int64_t HalfThePhysicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page_bytes = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page_bytes > 0 ? static_cast<std::int64_t>(pages) * page_bytes / 2 : std::int64_t{1} << 31;
}

// The cache file while it is written: unlinked as soon as it is made, so that only its descriptor
// holds it and a run killed while it decodes the frames (SIGKILL: no destructor runs) leaves no file
// behind; closed on every path out. Its name stays for the error messages.
class CacheFile {
 public:
  explicit CacheFile(const std::filesystem::path& directory) {
    std::string name = (directory / "handpose-forest-cache-XXXXXX").string();
    fd_ = mkstemp(name.data());
    if (fd_ < 0) ThrowFileError(directory, std::string("cannot create the forest training cache here: ") + std::strerror(errno));
    path_ = name;
    if (unlink(name.c_str()) != 0) {
      const std::string reason = std::strerror(errno);
      close(fd_);
      ThrowFileError(path_, "cannot unlink the forest training cache: " + reason);
    }
  }
  ~CacheFile() {
    if (fd_ >= 0) close(fd_);
  }
  CacheFile(const CacheFile&) = delete;
  CacheFile& operator=(const CacheFile&) = delete;

  // Appends bytes and zeros up to the next page; returns where the bytes start.
  std::size_t AppendPage(const void* data, std::size_t bytes) {
    const std::size_t start = size_;
    std::string padding(RoundUpToPage(bytes) - bytes, '\0');
    Write(data, bytes);
    Write(padding.data(), padding.size());
    return start;
  }
  void* MapReadOnly() const {
    void* mapping = mmap(nullptr, size_, PROT_READ, MAP_SHARED, fd_, 0);
    if (mapping == MAP_FAILED) ThrowFileError(path_, std::string("cannot map the forest training cache: ") + std::strerror(errno));
    return mapping;
  }
  std::size_t size() const { return size_; }

 private:
  void Write(const void* data, std::size_t bytes) {
    const char* next = static_cast<const char*>(data);
    while (bytes > 0) {
      const ssize_t written = write(fd_, next, bytes);
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) {
        ThrowFileError(path_, std::string("cannot write the forest training cache: ") + std::strerror(errno));
      }
      next += written;
      bytes -= static_cast<std::size_t>(written);
      size_ += static_cast<std::size_t>(written);
    }
  }

  std::filesystem::path path_;
  int fd_ = -1;
  std::size_t size_ = 0;
};

}  // namespace

void ForestTrainingSetOptions::Check() const {
  CheckInput(depth_unit_mm > 0, "ForestTrainingSetOptions", "depth_unit_mm must be positive");
}

ForestTrainingSet ForestTrainingSet::Load(const std::vector<std::filesystem::path>& folders, const ForestTrainingSetOptions& options) {
  options.Check();
  std::vector<SegmentationFrameFiles> files;
  for (const std::filesystem::path& folder : folders) {
    const std::vector<SegmentationFrameFiles> listed = ListSegmentationDataset(folder);
    files.insert(files.end(), listed.begin(), listed.end());
  }
  CheckInput(!files.empty(), "ForestTrainingSet", "no dataset folders given");
  ForestTrainingSet set;
  // The set's size, from its first frame (frames of other sizes are handled, only the choice is by it).
  ForestTrainingImage first = LoadSegmentationFrame(files.front(), options.depth_unit_mm);
  const std::int64_t estimated_bytes = static_cast<std::int64_t>(files.size()) * 3 * first.depth.rows * first.depth.cols;
  const bool always_page = options.memory_budget_bytes < 0;
  const std::int64_t budget = options.memory_budget_bytes > 0 ? options.memory_budget_bytes : HalfThePhysicalMemory();
  if (!always_page && estimated_bytes <= budget) {
    set.images_.push_back(std::move(first));
    for (std::size_t i = 1; i < files.size(); ++i) set.images_.push_back(LoadSegmentationFrame(files[i], options.depth_unit_mm));
  } else {
    std::error_code ec;
    const std::filesystem::path directory =
        options.cache_directory.empty() ? std::filesystem::temp_directory_path(ec) : options.cache_directory;
    CacheFile cache(directory);
    struct Placement {
      cv::Size size;
      std::size_t depth, mask;
    };
    std::vector<Placement> placements;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const ForestTrainingImage image = i == 0 ? std::move(first) : LoadSegmentationFrame(files[i], options.depth_unit_mm);
      const cv::Mat depth = image.depth.isContinuous() ? image.depth : image.depth.clone();
      const cv::Mat mask = image.mask.isContinuous() ? image.mask : image.mask.clone();
      const std::size_t depth_at = cache.AppendPage(depth.data, depth.total() * depth.elemSize());
      const std::size_t mask_at = cache.AppendPage(mask.data, mask.total() * mask.elemSize());
      placements.push_back({depth.size(), depth_at, mask_at});
    }
    set.mapping_ = cache.MapReadOnly();
    set.mapping_bytes_ = cache.size();
    auto* base = static_cast<unsigned char*>(set.mapping_);
    for (const Placement& p : placements) {
      set.images_.push_back({cv::Mat(p.size, CV_16UC1, base + p.depth), cv::Mat(p.size, CV_8UC1, base + p.mask)});
    }
  }
  for (const ForestTrainingImage& image : set.images_) set.raw_bytes_ += 3 * static_cast<std::int64_t>(image.depth.total());
  set.memory_budget_bytes_ = budget;
  return set;
}

ForestTrainingOptions ForestTrainingSet::FitToMemoryBudget(ForestTrainingOptions options) const {
  if (!is_mapped() || images_.empty()) return options;
  const std::int64_t image_bytes = std::max<std::int64_t>(1, raw_bytes_ / static_cast<std::int64_t>(images_.size()));
  options.images_per_chunk = static_cast<std::size_t>(std::max<std::int64_t>(1, memory_budget_bytes_ / 2 / image_bytes));
  // At least one node's histograms must fit (the trainer scores one node a pass at the least).
  options.max_histogram_bytes = std::min(options.max_histogram_bytes,
                                         static_cast<std::size_t>(std::max<std::int64_t>(1, memory_budget_bytes_ / 4)));
  return options;
}

ForestTrainingSet::ForestTrainingSet(ForestTrainingSet&& other) noexcept { *this = std::move(other); }

ForestTrainingSet& ForestTrainingSet::operator=(ForestTrainingSet&& other) noexcept {
  if (this != &other) {
    Unmap();
    images_ = std::move(other.images_);
    mapping_ = std::exchange(other.mapping_, nullptr);
    mapping_bytes_ = std::exchange(other.mapping_bytes_, 0);
    raw_bytes_ = std::exchange(other.raw_bytes_, 0);
    memory_budget_bytes_ = std::exchange(other.memory_budget_bytes_, 0);
    other.images_.clear();
  }
  return *this;
}

ForestTrainingSet::~ForestTrainingSet() { Unmap(); }

void ForestTrainingSet::Unmap() {
  images_.clear();  // the headers point into the mapping
  if (mapping_ != nullptr) munmap(mapping_, mapping_bytes_);
  mapping_ = nullptr;
  mapping_bytes_ = 0;
}

}  // namespace handpose
