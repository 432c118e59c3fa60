#include "handpose/model/fit_keypoints.h"

#include <gtest/gtest.h>

#include "handpose/core/camera_presets.h"
#include "handpose/core/joints_text.h"
#include "handpose/core/nyu_joints.h"
#include "testing/test_data.h"

namespace handpose {
namespace {

using testing::MissingSharedData;
using testing::SharedDataFile;

const char* kRightHand = "libhand/hand_palm_parent_medium_wrist_dec_0.05_right.dae";
const char* kLabels = "nyu/nyu_test_groundtruth_label_0001-2000.txt";

std::vector<KeypointTarget> NyuTargets(const HandModel& model, const JointFrame& uvd) {
  std::vector<KeypointTarget> targets;
  const std::vector<std::string> names = NyuEvaluationJointNames();
  for (int i = 0; i < kNyuEvaluationJointCount; ++i) {
    targets.push_back({model.FindKeypoint(names[static_cast<std::size_t>(i)]),
                       UvdToXyz(NyuCameraIntrinsics(), uvd.row(i).transpose())});
  }
  return targets;
}

TEST(FitKeypoints, NyuLabelsExperiment) {
  if (!SharedDataFile(kRightHand) || !SharedDataFile(kLabels)) GTEST_SKIP() << MissingSharedData(kLabels);
  const HandModel model = LoadHandModel(*SharedDataFile(kRightHand));
  const JointFrames labels = ReadJointsText(*SharedDataFile(kLabels));
  KeypointFitOptions options;
  options.fit_scale = true;
  options.reduced = std::getenv("REDUCED") != nullptr;
  std::optional<PoseCoefficients> previous;
  double total = 0;
  const int frames = 20;
  for (int f = 0; f < frames * 50; f += 50) {
    const auto targets = NyuTargets(model, labels[static_cast<std::size_t>(f)]);
    const KeypointFit fit = FitKeypoints(model, targets, std::nullopt, options);
    std::printf("frame %d: mean %.2f mm rms %.2f scale %.3f iters %d\n", f + 1, fit.mean_error_mm, fit.rms_error_mm,
                fit.scale, fit.iterations);
    total += fit.mean_error_mm;
  }
  std::printf("mean %.3f\n", total / frames);
}

}  // namespace
}  // namespace handpose
