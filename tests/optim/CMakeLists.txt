handpose_add_test(NAME optim_tests
  SOURCES
    box_bounds_test.cc
    nelder_mead_test.cc
    parallel_batch_objective_test.cc
    particle_swarm_test.cc
  DEPS handpose::optim
  LABELS optim)
