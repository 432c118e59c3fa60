handpose_add_module(NAME ik
  SOURCES
    src/angle_bounds.cc
    src/constant_velocity_filter.cc
    src/depth_refinement.cc
    src/ik_levenberg_marquardt.cc
    src/ik_objective.cc
    src/ik_solver.cc
    src/initial_ik_pose.cc
    src/make_ik_targets.cc
    src/make_pose_record.cc
    src/pose_record.cc
    src/find_person_scales.cc
    src/solve_ik_sequence.cc
  PUBLIC_DEPS handpose::core handpose::optim handpose::model
  PRIVATE_DEPS Ceres::ceres)
