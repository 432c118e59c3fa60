// Particle swarm minimisation over a box, with optional partial randomisation (PrPSO).
//
// The paper fits its 42-DOF hand to depth frames, and solves its 23-DOF IK, with PrPSO (Yasuda,
// Ohkura & Matsumura 2010): a particle swarm whose particles get a few coordinates re-drawn at random
// every generation, so that the swarm keeps exploring instead of collapsing on the first basin it
// finds. The objective is a batch objective: the whole swarm is scored in one call (one tiled render
// of 64 poses in model fitting).
//
// The swarm (constriction PSO, Clerc & Kennedy 2002, with the constants of the paper's published code):
//   - particle 0 starts at `start`; particle i > 0 at start + Uniform(-s r, s r) per coordinate,
//     projected into the bounds; velocities start Uniform(-s r, s r), r = search_radius (per
//     coordinate), s = initial_scatter (default 1);
//   - every generation, for each particle and coordinate d (r_p, r_g fresh Uniform(0, 1) draws):
//       v_d <- kappa (v_d + c_p r_p (p_best_d - x_d) + c_g r_g (g_best_d - x_d)),  |v_d| <= r_d,
//       x_d <- x_d + v_d, projected into the bounds,
//     with c_p = cognitive = 2.8, c_g = social = 1.3, phi = c_p + c_g = 4.1 and
//     kappa = 2 / |2 - phi - sqrt(phi^2 - 4 phi)| = 0.7298 (or a given `constriction`: the published
//     code's disabled PrPSO branch used the inertia-weight form, w = 0.7 and accelerations summing to
//     C = 3, i.e. constriction 0.7, cognitive = social = 1.5 / 0.7). Differences of angular
//     coordinates are taken the short way round (BoxBounds::Difference). The update is synchronous: g_best is the best
//     point of the previous generations, the whole new generation is scored in one batch call.
//   - partial randomisation (partial_randomization = Pr > 0): after the move, every coordinate of every
//     particle except the one that holds the global best is, with probability Pr, re-drawn:
//       kDecayingRadius (default): x_d <- x_d + Uniform(-s_g r_d, s_g r_d), projected, where the scale
//         s_g falls geometrically from 1 at generation 1 to randomization_final_scale (1e-4) at
//         generation max_generations: s_g = final_scale^((g - 1) / (max_generations - 1));
//       kWithinBounds: x_d <- Uniform(lower_d, upper_d), a fresh start of the coordinate (measured
//         worse than kDecayingRadius on every test function, docs/results.md, "Optimisers").
//     The velocity is left as it is. Pr = 0 gives the plain swarm. The default, 1/dimension, re-draws
//     one coordinate a particle a generation on average.
//   - the run stops after max_generations, or when the spread of the swarm, the Euclidean norm of the
//     per-coordinate (max - min) over the particles' current positions, falls under spread_tolerance,
//     or when the best value reaches target_value. (Angular coordinates enter the spread unwrapped.)
//
// Determinism: every particle draws from its own stream Rng(seed, particle), the draws are made in a
// fixed order on the calling thread, and only the objective may run in parallel, so a seed gives the
// same result for any thread count (given a deterministic objective). The generation loop allocates
// nothing (all buffers are sized before it), apart from what the objective does.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "handpose/optim/box_bounds.h"
#include "handpose/optim/objective.h"

namespace handpose {

enum class PartialRandomizationRange {
  // Re-drawn within a radius around the particle that shrinks over the generations.
  kDecayingRadius,
  // Re-drawn uniformly within the bounds.
  kWithinBounds,
};

struct ParticleSwarmOptions {
  // The value of partial_randomization that means 1 / dimension.
  static constexpr double kOneOverDimension = -1.0;

  // Particles (the paper: 64 for model fitting, 32 for IK). >= 2.
  int swarm_size = 64;
  // Generations after the initial one (the paper: up to 300; IK 10-90). >= 1.
  int max_generations = 300;
  // Stop when the norm of the per-coordinate spread (max - min) of the swarm falls under this; 0 never.
  double spread_tolerance = 1e-3;
  // Stop as soon as the best value is <= this (-infinity: never).
  double target_value = -std::numeric_limits<double>::infinity();
  // Per-coordinate search radius r: the initial scatter, the velocity limit and the randomisation
  // radius. Empty: radius_fraction * (upper - lower), which needs finite bounds. Entries finite and
  // >= 0 (0 freezes the coordinate at its start value).
  Eigen::VectorXd search_radius;
  // The radius, as a fraction of the bounds' width, when search_radius is empty (the paper: 0.4). > 0.
  double radius_fraction = 0.4;
  // The initial scatter of positions and velocities as a fraction of the radius, in (0, 1]: from a
  // good start (the previous frame's pose) a swarm scattered over the whole radius in every
  // coordinate at once spends its first generations on poses worse than the start.
  double initial_scatter = 1;
  // Acceleration towards the particle's own best (c_p). >= 0.
  double cognitive = 2.8;
  // Acceleration towards the swarm's best (c_g). >= 0.
  double social = 1.3;
  // The factor kappa of the update; 0 (default) = Clerc's 2 / |2 - phi - sqrt(phi^2 - 4 phi)| with
  // phi = cognitive + social, which needs phi > 4. A value in (0, 1) gives the inertia-weight form
  // v <- w v + a_p r_p (..) + a_g r_g (..) with w = constriction, a_p = w cognitive, a_g = w social.
  double constriction = 0;
  // Probability with which each coordinate of each particle (but the best) is re-drawn every
  // generation, in [0, 1]; 0 = plain PSO; kOneOverDimension (default) = 1 / dimension.
  double partial_randomization = kOneOverDimension;
  // Where a re-drawn coordinate goes.
  PartialRandomizationRange randomization_range = PartialRandomizationRange::kDecayingRadius;
  // kDecayingRadius: the radius scale at the last generation, in (0, 1].
  double randomization_final_scale = 1e-4;
  std::uint64_t seed = 1;

  // Throws handpose::Error on a bad value.
  void Check() const;
  // The factor kappa in use: constriction, or when 0, 2 / |2 - phi - sqrt(phi^2 - 4 phi)|.
  double Constriction() const;
};

enum class ParticleSwarmStop {
  kMaxGenerations,  // ran max_generations
  kSpread,          // the swarm's spread fell under spread_tolerance
  kTargetValue,     // the best value reached target_value
};

struct ParticleSwarmResult {
  Eigen::VectorXd x;  // the best point found (inside the bounds)
  double value = std::numeric_limits<double>::infinity();
  // Generations run after the initial one (0 when the initial swarm already met target_value).
  int generations = 0;
  // Points scored (swarm_size * (generations + 1)).
  std::int64_t evaluations = 0;
  // The best value after the initial swarm and after every generation (generations + 1 entries).
  std::vector<double> best_values;
  // The final spread of the swarm.
  double spread = 0;
  ParticleSwarmStop stop = ParticleSwarmStop::kMaxGenerations;
};

// Minimises objective over bounds from start (projected into the bounds first).
ParticleSwarmResult MinimizeParticleSwarm(const BatchObjective& objective, const BoxBounds& bounds,
                                          const Eigen::VectorXd& start, const ParticleSwarmOptions& options = {});
// The same with particles 1..k started at the k columns of other_starts, projected into the bounds
// (other guesses, such as a motion prediction; k < swarm_size; their velocities are drawn as for
// every particle), the others scattered around start as above.
ParticleSwarmResult MinimizeParticleSwarm(const BatchObjective& objective, const BoxBounds& bounds,
                                          const Eigen::VectorXd& start, const Eigen::MatrixXd& other_starts,
                                          const ParticleSwarmOptions& options);

const char* ToString(ParticleSwarmStop stop);

}  // namespace handpose
