handpose_add_test(NAME fit_tests
  SOURCES
    fit_frame_test.cc
    fit_objective_test.cc
  DEPS handpose::fit handpose::testing_model
  LABELS fit)
