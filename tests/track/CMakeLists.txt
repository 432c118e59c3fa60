handpose_add_test(NAME track_tests
  SOURCES
    convert_sensor_depth_test.cc
    depth_directory_source_test.cc
    depth_refinement_test.cc
    draw_tracked_frame_test.cc
    find_hand_center_test.cc
    keypoint_refiner_test.cc
    openni2_source_test.cc
  DEPS handpose::track handpose::testing_render
  LABELS track)

# The whole pipeline on rendered frames (needs EGL).
handpose_add_test(NAME track_pipeline_tests
  SOURCES hand_tracker_test.cc depth_agreement_test.cc tracker_models_test.cc
  DEPS handpose::track handpose::render handpose::eval handpose::testing_model opencv_imgproc
  LABELS track)
