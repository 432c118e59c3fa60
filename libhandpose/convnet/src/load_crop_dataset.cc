#include "handpose/convnet/load_crop_dataset.h"

#include <atomic>
#include <mutex>
#include <numeric>

#include "handpose/convnet/preprocess_hand.h"
#include "handpose/core/camera_presets.h"
#include "handpose/core/dataset_layout.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/nyu_joints.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/core/random.h"

namespace handpose {

CropDatasetOptions::CropDatasetOptions()
    : camera(NyuCameraIntrinsics()),
      keypoints(NyuEvaluationJointIndices().begin(), NyuEvaluationJointIndices().end()),
      center_keypoints(keypoints) {}

void CropDatasetOptions::Check() const {
  camera.Check();
  CheckInput(!keypoints.empty(), "CropDatasetOptions", "needs at least one keypoint");
  CheckInput(!center_keypoints.empty(), "CropDatasetOptions", "needs at least one centre keypoint");
  for (int k : keypoints) CheckInput(k >= 0, "CropDatasetOptions", "keypoint indices must be >= 0");
  for (int k : center_keypoints) CheckInput(k >= 0, "CropDatasetOptions", "centre keypoint indices must be >= 0");
  for (int c : cameras) CheckInput(c >= 1, "CropDatasetOptions", "cameras are numbered from 1");
  CheckInput(crops_per_view >= 1 && crops_per_view <= static_cast<int>(keypoints.size()), "CropDatasetOptions",
             "crops_per_view must lie in [1, the keypoints' count]");
  parallel.Check();
}

CropDataset LoadCropDataset(const std::filesystem::path& directory, const PreprocessOptions& preprocessing,
                            const CropDatasetOptions& options, const ProgressCallback& progress) {
  options.Check();
  preprocessing.Check();
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec)) ThrowFileError(directory, "no such dataset folder");
  const std::filesystem::path joint_path = directory / kJointDataFileName;
  if (!std::filesystem::exists(joint_path, ec)) {
    ThrowFileError(joint_path, "no such file: a ConvNet dataset needs its keypoints");
  }
  const NyuJointData joints = ReadNyuJointData(joint_path);
  const int camera_count = static_cast<int>(joints.joint_uvd.size());
  std::vector<int> cameras = options.cameras;
  if (cameras.empty()) {
    for (int c = 1; c <= camera_count; ++c) cameras.push_back(c);
  }
  for (int c : cameras) {
    if (c > camera_count) {
      ThrowFileError(joint_path, "has " + std::to_string(camera_count) + " camera(s), camera " + std::to_string(c) +
                                     " was asked for");
    }
  }
  int max_index = 0;
  for (int k : options.keypoints) max_index = std::max(max_index, k);
  for (int k : options.center_keypoints) max_index = std::max(max_index, k);

  CropDataset dataset;
  dataset.directory = directory;
  dataset.camera = options.camera;
  for (int k : options.keypoints) {
    dataset.keypoint_names.push_back(static_cast<std::size_t>(k) < joints.joint_names.size()
                                         ? joints.joint_names[static_cast<std::size_t>(k)]
                                         : "keypoint " + std::to_string(k));
  }
  // The views, camera-major; a refiner's dataset holds crops_per_view samples a view, one after another.
  const int per_view = options.center == CropCenter::kOneKeypoint ? options.crops_per_view : 1;
  for (int c : cameras) {
    const JointFrames& frames = joints.joint_uvd[static_cast<std::size_t>(c - 1)];
    for (std::size_t f = 0; f < frames.size(); ++f) {
      if (frames[f].rows() <= max_index) {
        ThrowFileError(joint_path, "camera " + std::to_string(c) + " frame " + std::to_string(f + 1) + " has " +
                                       std::to_string(frames[f].rows()) + " keypoints, index " +
                                       std::to_string(max_index) + " was asked for");
      }
      CropSampleInfo info;
      info.camera = c;
      info.frame = static_cast<int>(f) + 1;
      for (int j = 0; j < per_view; ++j) dataset.info.push_back(info);
    }
  }
  CheckInput(!dataset.info.empty(), joint_path.string(), "holds no frames");
  dataset.samples.resize(dataset.info.size());

  std::mutex progress_mutex;
  std::atomic<std::int64_t> done{0};
  const auto total = static_cast<std::int64_t>(dataset.info.size());
  const std::int64_t views = total / per_view;
  const std::size_t keypoint_count = options.keypoints.size();
  ParallelOptions parallel = options.parallel;
  if (parallel.grain <= 0) parallel.grain = 1;
  ParallelFor(
      0, views,
      [&](std::int64_t begin, std::int64_t end) {
        std::vector<int> order(keypoint_count);
        for (std::int64_t view = begin; view < end; ++view) {
          const std::size_t first = static_cast<std::size_t>(view * per_view);
          const CropSampleInfo& view_info = dataset.info[first];
          const JointFrame& uvd = joints.joint_uvd[static_cast<std::size_t>(view_info.camera - 1)]
                                                  [static_cast<std::size_t>(view_info.frame - 1)];
          const std::filesystem::path depth_path =
              directory / DatasetFrameFileName(FrameKind::kDepth, view_info.camera, view_info.frame);
          const cv::Mat depth = ReadDepthPng(depth_path, options.camera);
          if (options.center == CropCenter::kOneKeypoint) {
            // The refiner's keypoints of this view: the first per_view of a shuffle drawn from stream
            // `view` (distinct, as per_view <= the keypoints' count).
            std::iota(order.begin(), order.end(), 0);
            Rng rng(options.center_seed, static_cast<std::uint64_t>(view));
            for (std::size_t k = keypoint_count; k > 1; --k) std::swap(order[k - 1], order[rng.UniformIndex(k)]);
          }
          for (int j = 0; j < per_view; ++j) {
            CropSampleInfo& info = dataset.info[first + static_cast<std::size_t>(j)];
            Eigen::Vector3d center = Eigen::Vector3d::Zero();
            if (options.center == CropCenter::kOneKeypoint) {
              info.center_keypoint = order[static_cast<std::size_t>(j)];
              center = uvd.row(options.keypoints[static_cast<std::size_t>(info.center_keypoint)]).transpose();
            } else {
              for (int k : options.center_keypoints) center += uvd.row(k).transpose();
              center /= static_cast<double>(options.center_keypoints.size());
            }
            if (!center.allFinite() || center.z() <= 0) {
              ThrowFileError(joint_path, "camera " + std::to_string(info.camera) + " frame " +
                                             std::to_string(info.frame) + ": the hand centre has no positive depth");
            }
            info.crop = MakeHandCrop(options.camera, center, preprocessing);
            CropSample& sample = dataset.samples[first + static_cast<std::size_t>(j)];
            sample.only_heatmap = info.center_keypoint;
            sample.depth = CropNormalizedDepth(depth, info.crop, preprocessing);
            for (int k : options.keypoints) {
              const Eigen::Vector3d p = uvd.row(k).transpose();
              info.keypoints_uvd.push_back(p);
              sample.keypoints.push_back(info.crop.ImageToCrop(p.head<2>()));
            }
          }
          const std::int64_t count = (done += per_view);
          if (progress) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            progress(count, total);
          }
        }
      },
      parallel);
  return dataset;
}

}  // namespace handpose
