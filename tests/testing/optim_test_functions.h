// Standard test functions of global optimisation with known minima, shared by the optim tests and
// benchmarks/optim_comparison: sphere (convex), Rosenbrock (a curved valley), Rastrigin, Ackley and
// Griewank (many local minima). Each has its minimum value 0; the usual search boxes are given, and a
// start point away from the minimum (80% of the way from lower to upper in every coordinate, so that
// a swarm centred on the start does not sit on the optimum).
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "handpose/optim/box_bounds.h"

namespace handpose::testing {

struct OptimTestFunction {
  std::string name;
  double (*value)(const Eigen::Ref<const Eigen::VectorXd>& x);
  double lower, upper;  // the box in every coordinate
  double minimizer;     // the minimum is at minimizer in every coordinate, with value 0

  BoxBounds Bounds(int dimension) const { return BoxBounds::Uniform(dimension, lower, upper); }
  Eigen::VectorXd Start(int dimension) const {
    return Eigen::VectorXd::Constant(dimension, lower + 0.8 * (upper - lower));
  }
  Eigen::VectorXd Minimizer(int dimension) const { return Eigen::VectorXd::Constant(dimension, minimizer); }
};

inline double Sphere(const Eigen::Ref<const Eigen::VectorXd>& x) { return x.squaredNorm(); }

inline double Rosenbrock(const Eigen::Ref<const Eigen::VectorXd>& x) {
  double sum = 0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i + 1] - x[i] * x[i];
    const double b = 1 - x[i];
    sum += 100 * a * a + b * b;
  }
  return sum;
}

inline double Rastrigin(const Eigen::Ref<const Eigen::VectorXd>& x) {
  double sum = 10.0 * static_cast<double>(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) sum += x[i] * x[i] - 10 * std::cos(2 * std::numbers::pi * x[i]);
  return sum;
}

inline double Ackley(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const double n = static_cast<double>(x.size());
  double squares = 0, cosines = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    squares += x[i] * x[i];
    cosines += std::cos(2 * std::numbers::pi * x[i]);
  }
  return -20 * std::exp(-0.2 * std::sqrt(squares / n)) - std::exp(cosines / n) + 20 + std::numbers::e;
}

inline double Griewank(const Eigen::Ref<const Eigen::VectorXd>& x) {
  double sum = 0, product = 1;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    sum += x[i] * x[i] / 4000;
    product *= std::cos(x[i] / std::sqrt(static_cast<double>(i + 1)));
  }
  return 1 + sum - product;
}

inline OptimTestFunction SphereFunction() { return OptimTestFunction{"sphere", Sphere, -5.12, 5.12, 0}; }
inline OptimTestFunction RosenbrockFunction() { return OptimTestFunction{"Rosenbrock", Rosenbrock, -5, 10, 1}; }
inline OptimTestFunction RastriginFunction() { return OptimTestFunction{"Rastrigin", Rastrigin, -5.12, 5.12, 0}; }
inline OptimTestFunction AckleyFunction() { return OptimTestFunction{"Ackley", Ackley, -32.768, 32.768, 0}; }
inline OptimTestFunction GriewankFunction() { return OptimTestFunction{"Griewank", Griewank, -600, 600, 0}; }

}  // namespace handpose::testing
