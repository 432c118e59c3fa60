handpose_add_module(NAME eval
  SOURCES
    src/joint_errors.cc
    src/load_joint_file.cc
    src/success_plot.cc
    src/evaluation_report.cc
  PUBLIC_DEPS handpose::core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs)
