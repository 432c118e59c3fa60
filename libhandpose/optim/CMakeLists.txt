handpose_add_module(NAME optim
  SOURCES
    src/box_bounds.cc
    src/dense_levenberg_marquardt.cc
    src/nelder_mead.cc
    src/parallel_batch_objective.cc
    src/particle_swarm.cc
  PUBLIC_DEPS handpose::core Eigen3::Eigen)
