handpose_add_module(NAME fit
  SOURCES
    src/calibrate_hand_shape.cc
    src/evaluate_fit.cc
    src/fit_dataset.cc
    src/fit_frame.cc
    src/fit_objective.cc
    src/hand_points_center.cc
    src/hand_visibility.cc
    src/mask_observed_depth.cc
  PUBLIC_DEPS handpose::render handpose::optim handpose::forest
  PRIVATE_DEPS opencv_imgproc)
