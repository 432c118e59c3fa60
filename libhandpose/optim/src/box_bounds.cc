#include "handpose/optim/box_bounds.h"

#include <cmath>
#include <numbers>
#include <string>

#include "handpose/core/error.h"

namespace handpose {
namespace {

constexpr double kTurn = 2 * std::numbers::pi;

bool SpansWholeTurn(double lower, double upper) { return upper - lower >= kTurn; }

}  // namespace

BoxBounds BoxBounds::Uniform(int dimension, double lower, double upper) {
  CheckInput(dimension >= 1, "BoxBounds::Uniform", "dimension must be >= 1");
  BoxBounds bounds;
  bounds.lower = Eigen::VectorXd::Constant(dimension, lower);
  bounds.upper = Eigen::VectorXd::Constant(dimension, upper);
  return bounds;
}

void BoxBounds::Check() const {
  CheckInput(lower.size() >= 1, "BoxBounds", "the bounds have no coordinate");
  CheckInput(lower.size() == upper.size(), "BoxBounds",
             "lower has " + std::to_string(lower.size()) + " entries but upper " + std::to_string(upper.size()));
  CheckInput(angular.empty() || angular.size() == static_cast<std::size_t>(lower.size()), "BoxBounds",
             "angular must be empty or have one flag a coordinate (" + std::to_string(lower.size()) + "), not " +
                 std::to_string(angular.size()));
  for (int i = 0; i < Dimension(); ++i) {
    const std::string where = "coordinate " + std::to_string(i) + ": ";
    CheckInput(!std::isnan(lower[i]) && !std::isnan(upper[i]), "BoxBounds", where + "a bound is NaN");
    CheckInput(lower[i] <= upper[i], "BoxBounds",
               where + "lower " + std::to_string(lower[i]) + " > upper " + std::to_string(upper[i]));
    CheckInput(!IsAngular(i) || (std::isfinite(lower[i]) && std::isfinite(upper[i])), "BoxBounds",
               where + "an angular coordinate needs finite bounds");
  }
}

void BoxBounds::CheckPoint(const Eigen::Ref<const Eigen::VectorXd>& x, const char* context) const {
  CheckInput(x.size() == lower.size(), context,
             "the point has " + std::to_string(x.size()) + " coordinates but the bounds " +
                 std::to_string(lower.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    CheckInput(std::isfinite(x[i]), context, "coordinate " + std::to_string(i) + " of the point is not finite");
  }
}

double BoxBounds::Difference(int i, double a, double b) const {
  const double d = a - b;
  if (!IsAngular(i)) return d;
  // Into [-pi, pi).
  return d - kTurn * std::floor((d + std::numbers::pi) / kTurn);
}

double BoxBounds::Project(int i, double x) const {
  const double lo = lower[i];
  const double hi = upper[i];
  if (IsAngular(i) && SpansWholeTurn(lo, hi)) {
    const double wrapped = x - kTurn * std::floor((x - lo) / kTurn);
    // Rounding can land exactly on lo + 2 pi.
    return wrapped < lo + kTurn ? wrapped : lo;
  }
  return x < lo ? lo : (x > hi ? hi : x);
}

void BoxBounds::Project(Eigen::Ref<Eigen::VectorXd> x) const {
  for (int i = 0; i < Dimension(); ++i) x[i] = Project(i, x[i]);
}

bool BoxBounds::Contains(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != lower.size()) return false;
  for (int i = 0; i < Dimension(); ++i) {
    if (!(x[i] >= lower[i] && x[i] <= upper[i])) return false;
  }
  return true;
}

}  // namespace handpose
