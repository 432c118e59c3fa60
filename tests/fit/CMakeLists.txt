handpose_add_test(NAME fit_tests
  SOURCES
    calibrate_hand_shape_test.cc
    fit_dataset_test.cc
    fit_frame_test.cc
    fit_objective_test.cc
    hand_points_center_test.cc
    hand_visibility_test.cc
  DEPS handpose::fit handpose::synth handpose::testing_model
  LABELS fit)
