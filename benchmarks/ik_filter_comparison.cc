// A plain program (not Google Benchmark): jitter against lag of the IK's constant-velocity Kalman
// filter on a synthetic track. The default hand moves at constant velocity (position, orientation and
// finger angles ramp), reverses at frame 100 and stops at frame 150; its 14 NYU keypoints, with
// Gaussian noise (sigma_uv px, sigma_d mm), are the 3D targets of the IK (PrPSO then LM, 23 DOF,
// temporal start). For filter settings q (process noise) it prints: jitter (RMS second difference of
// the fitted keypoints, mm; the truth's is 0 except at the two turns), error against the truth (mean
// keypoint distance, mm) and lag (the shift k in 0..8 frames that best aligns the fitted track with
// the truth k frames earlier). Prints the table of docs/results.md, "Inverse kinematics".
#include <cmath>
#include <cstdio>
#include <vector>

#include "handpose/core/camera_presets.h"
#include "handpose/core/random.h"
#include "handpose/ik/make_pose_record.h"
#include "handpose/ik/solve_ik_sequence.h"
#include "handpose/model/reduced_pose.h"

namespace handpose {
namespace {

constexpr int kFrames = 200;

PoseCoefficients TruePose(int t) {
  // Phase: up to frame 100 forward, then back to frame 150, then still.
  const double s = t <= 100 ? t : (t <= 150 ? 200 - t : 50);
  ReducedPose reduced = ReducedPose::Zero();
  reduced.head<3>() << -40 + 0.8 * s, -10 + 0.3 * s, 650 - 0.5 * s;
  reduced.segment<3>(3) << 0.1 + 0.004 * s, -0.2 + 0.003 * s, 0.05;
  reduced[9] = -0.2 - 0.003 * s;
  for (int f = 0; f < 4; ++f) reduced[11 + 3 * f + 1] = -0.2 - 0.006 * s;
  return ExpandReducedPose(reduced);
}

std::vector<std::vector<Eigen::Vector3d>> Keypoints(const HandModel& model, const std::vector<PoseCoefficients>& poses) {
  const std::vector<int> indices = NyuEvaluationKeypoints(model);
  std::vector<std::vector<Eigen::Vector3d>> tracks;
  for (const PoseCoefficients& pose : poses) {
    const auto positions = model.KeypointPositions(pose, 1.0);
    std::vector<Eigen::Vector3d> frame;
    for (int k : indices) frame.push_back(positions[static_cast<std::size_t>(k)]);
    tracks.push_back(frame);
  }
  return tracks;
}

void Run() {
  const HandModel model = LoadHandModel(DefaultHandModelPath());
  const IkObjective objective(model, NyuCameraIntrinsics());
  const double sigma_uv = 1.5, sigma_d = 4.0;
  std::vector<PoseCoefficients> truth;
  std::vector<std::vector<IkTarget>> frames;
  Rng rng(3);
  for (int t = 0; t < kFrames; ++t) {
    truth.push_back(TruePose(t));
    const auto positions = model.KeypointPositions(truth.back(), 1.0);
    std::vector<IkTarget> targets;
    for (int k : NyuEvaluationKeypoints(model)) {
      IkTarget target;
      target.keypoint = k;
      target.uvd = XyzToUvd(objective.camera(), positions[static_cast<std::size_t>(k)]);
      Eigen::Vector3d noise;
      noise << rng.Normal(0, sigma_uv), rng.Normal(0, sigma_uv), rng.Normal(0, sigma_d);  // drawn in order
      target.uvd += noise;
      target.has_depth = true;
      targets.push_back(target);
    }
    frames.push_back(targets);
  }
  const auto true_keypoints = Keypoints(model, truth);
  std::printf("noise: %.1f px (u, v), %.1f mm (d); %d frames\n", sigma_uv, sigma_d, kFrames);
  std::printf("%-24s %12s %12s %10s\n", "filter", "jitter mm", "error mm", "lag frames");
  for (double q : {0.0, 2.0, 0.5, 0.1, 0.02}) {
    IkSequenceOptions options;
    options.estimate_scale = false;
    options.filter = q > 0;
    if (q > 0) {
      options.filter_options.process_noise = q;
      options.filter_options.measurement_noise = 1.0;
    }
    const IkSequenceResult result = SolveIkSequence(objective, frames, options);
    std::vector<PoseCoefficients> fitted;
    for (const IkResult& frame : result.frames) fitted.push_back(frame.coefficients);
    const auto keypoints = Keypoints(model, fitted);
    double jitter = 0, error = 0;
    int n = 0;
    for (int t = 1; t + 1 < kFrames; ++t) {
      for (std::size_t k = 0; k < keypoints[0].size(); ++k) {
        const auto& a = keypoints;
        jitter += (a[static_cast<std::size_t>(t + 1)][k] - 2 * a[static_cast<std::size_t>(t)][k] +
                   a[static_cast<std::size_t>(t - 1)][k]).squaredNorm();
        error += (a[static_cast<std::size_t>(t)][k] - true_keypoints[static_cast<std::size_t>(t)][k]).norm();
        ++n;
      }
    }
    int best_lag = 0;
    double best = 1e300;
    for (int lag = 0; lag <= 8; ++lag) {
      double sum = 0;
      for (int t = 20 + lag; t < 100; ++t) {  // the constant-velocity stretch
        for (std::size_t k = 0; k < keypoints[0].size(); ++k) {
          sum += (keypoints[static_cast<std::size_t>(t)][k] - true_keypoints[static_cast<std::size_t>(t - lag)][k]).norm();
        }
      }
      sum /= 100 - 20 - lag;
      if (sum < best) {
        best = sum;
        best_lag = lag;
      }
    }
    char name[64];
    std::snprintf(name, sizeof(name), q > 0 ? "Kalman q=%.2f r=1" : "none", q);
    std::printf("%-24s %12.3f %12.3f %10d\n", name, std::sqrt(jitter / n), error / n, best_lag);
  }
}

}  // namespace
}  // namespace handpose

int main() {
  handpose::Run();
  return 0;
}
