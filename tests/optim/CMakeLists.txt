set(optim_test_sources
    box_bounds_test.cc
    dense_levenberg_marquardt_test.cc
    nelder_mead_test.cc
    parallel_batch_objective_test.cc
    particle_swarm_test.cc)
# The allocation counter interposes malloc, which AddressSanitizer and ThreadSanitizer own.
if(NOT HANDPOSE_SANITIZE AND NOT HANDPOSE_TSAN)
  list(APPEND optim_test_sources allocation_test.cc)
endif()
handpose_add_test(NAME optim_tests
  SOURCES ${optim_test_sources}
  DEPS handpose::optim
  LABELS optim)
