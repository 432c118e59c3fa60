handpose_add_test(NAME forest_tests
  SOURCES
    depth_feature_test.cc
    forest_inference_test.cc
    forest_training_set_test.cc
    median_filter_mask_test.cc
    segmentation_dataset_test.cc
    threshold_bin_search_test.cc
    train_forest_test.cc
  DEPS handpose::forest
  LABELS forest)

# Label making from colour, tested on synthetic frames of a hand painted red (synth renders them
# with EGL: hence the label synth too, under which the sanitized run leaves out Mesa's leaks).
handpose_add_test(NAME forest_label_tests
  SOURCES label_hand_from_color_test.cc
  DEPS handpose::forest handpose::synth handpose::testing_model opencv_imgproc
  LABELS "forest;synth")
