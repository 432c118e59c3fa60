handpose_add_test(NAME ik_tests
  SOURCES
    constant_velocity_filter_test.cc
    ik_objective_test.cc
    ik_solver_test.cc
    make_ik_targets_test.cc
    pose_record_test.cc
  DEPS handpose::ik handpose::testing_model
  LABELS ik)
