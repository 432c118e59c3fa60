// The search space of the optimisers: a box lower <= x <= upper, with optional angular (periodic)
// coordinates. Model fitting and IK search over pose coefficients that are partly lengths (mm) and
// partly angles (radians); for an angle, the difference between two values is taken the short way
// round the circle (a - b wrapped into [-pi, pi)), as the paper's published code does for its angle
// coefficients, so that a particle at 3.1 rad is pulled towards -3.1 rad across pi, not back across 0.
//
// Solvers keep their points in the box by projection (Project): an ordinary coordinate is clipped to
// [lower, upper]; an angular coordinate whose bounds span a whole turn (upper - lower >= 2 pi) is
// wrapped into [lower, lower + 2 pi) instead, and one with narrower bounds is clipped like any other.
// Infinite bounds are allowed (then nothing is clipped on that side), but the particle swarm needs
// finite bounds or an explicit search radius.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace handpose {

struct BoxBounds {
  // Lower and upper limits, one entry a coordinate; lower <= upper, no NaN, +-infinity allowed.
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  // Empty (no angular coordinate) or one flag a coordinate: true = periodic with period 2 pi.
  // Angular coordinates need finite bounds.
  std::vector<bool> angular;

  // The box [lower, upper]^dimension.
  static BoxBounds Uniform(int dimension, double lower, double upper);

  int Dimension() const { return static_cast<int>(lower.size()); }
  bool IsAngular(int i) const { return !angular.empty() && angular[static_cast<std::size_t>(i)]; }

  // Throws handpose::Error unless the bounds are well formed (sizes, order, NaN, angular flags).
  void Check() const;
  // Throws unless x has Dimension() entries, all finite (context names the caller in the message).
  void CheckPoint(const Eigen::Ref<const Eigen::VectorXd>& x, const char* context) const;

  // a - b in coordinate i; the short way round (in [-pi, pi)) for an angular coordinate.
  double Difference(int i, double a, double b) const;
  // Coordinate i of a point projected into the box (clipped, or wrapped for a whole-turn angle).
  double Project(int i, double x) const;
  // Projects every coordinate of x in place.
  void Project(Eigen::Ref<Eigen::VectorXd> x) const;
  // Whether x lies in the box (with angular coordinates as they would be after Project).
  bool Contains(const Eigen::Ref<const Eigen::VectorXd>& x) const;
};

}  // namespace handpose
