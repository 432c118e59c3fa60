handpose_add_test(NAME core_tests
  SOURCES
    binary_file_test.cc
    camera_test.cc
    depth_png_test.cc
    file_io_test.cc
    find_model_file_test.cc
    joints_text_test.cc
    mat_file_test.cc
    nyu_dataset_test.cc
    parallel_for_test.cc
    printable_text_test.cc
    png_io_test.cc
    progress_test.cc
    random_test.cc
  DEPS handpose::core
  LABELS core)
