handpose_add_test(NAME eval_tests
  SOURCES
    joint_errors_test.cc
    load_joint_file_test.cc
    report_and_plot_test.cc
  DEPS handpose::eval
  LABELS eval)
