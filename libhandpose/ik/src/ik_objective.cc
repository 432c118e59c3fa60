#include "handpose/ik/ik_objective.h"

#include <array>
#include <cmath>

#include "handpose/core/error.h"

namespace handpose {
namespace {

// Targets a frame holds at most for the fixed residual buffer of Value (NYU: 14, all 36 keypoints: 36).
constexpr std::size_t kMaxTargets = 64;

}  // namespace

void IkObjectiveOptions::Check() const {
  CheckInput(std::isfinite(depth_weight) && depth_weight >= 0, "IkObjectiveOptions", "depth_weight must be >= 0");
  CheckInput(std::isfinite(bound_weight) && bound_weight >= 0, "IkObjectiveOptions", "bound_weight must be >= 0");
  CheckInput(std::isfinite(min_depth_mm) && min_depth_mm > 0, "IkObjectiveOptions", "min_depth_mm must be > 0");
  CheckInput(std::isfinite(occlusion_tolerance_mm) && occlusion_tolerance_mm >= 0, "IkObjectiveOptions",
             "occlusion_tolerance_mm must be >= 0");
  CheckInput(std::isfinite(front_tolerance_mm) && front_tolerance_mm >= 0, "IkObjectiveOptions",
             "front_tolerance_mm must be >= 0");
  CheckInput(std::isfinite(image_tolerance_px) && image_tolerance_px >= 0, "IkObjectiveOptions",
             "image_tolerance_px must be >= 0");
  CheckInput(std::isfinite(articulation_prior_weight) && articulation_prior_weight >= 0, "IkObjectiveOptions",
             "articulation_prior_weight must be >= 0");
}

IkObjective::IkObjective(const HandModel& model, const CameraIntrinsics& camera, const IkObjectiveOptions& options)
    : model_(&model), camera_(camera), options_(options) {
  options_.Check();
  camera_.Check();
}

void IkObjective::SetArticulationPrior(const PoseCoefficients& prior) {
  CheckPoseCoefficients(prior, "IkObjective articulation prior");
  prior_ = prior;
  has_prior_ = true;
}

double IkObjective::Value(const PoseCoefficients& coefficients, double scale, const std::vector<IkTarget>& targets,
                          std::vector<RigidTransform<double>>& joints) const {
  CheckInput(targets.size() <= kMaxTargets, "IkObjective", "more than 64 targets");
  std::array<double, 3 * kMaxTargets + kPriorResidualCount> residuals;
  Residuals(coefficients.data(), scale, targets, joints, residuals.data());
  double sum = 0;
  const int count = ResidualCount(targets.size());
  for (int i = 0; i < count; ++i) sum += residuals[static_cast<std::size_t>(i)] * residuals[static_cast<std::size_t>(i)];
  if (options_.bound_weight > 0) sum += options_.bound_weight * BoundPenalty(coefficients);
  return sum;
}

double IkObjective::Value(const PoseCoefficients& coefficients, double scale,
                          const std::vector<IkTarget>& targets) const {
  std::vector<RigidTransform<double>> joints;
  return Value(coefficients, scale, targets, joints);
}

}  // namespace handpose
