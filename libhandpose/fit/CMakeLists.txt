handpose_add_module(NAME fit
  SOURCES
    src/fit_frame.cc
    src/fit_objective.cc
    src/mask_observed_depth.cc
  PUBLIC_DEPS handpose::render handpose::optim
  PRIVATE_DEPS opencv_imgproc)
