handpose_add_test(NAME forest_tests
  SOURCES
    depth_feature_test.cc
    segmentation_dataset_test.cc
    train_forest_test.cc
  DEPS handpose::forest
  LABELS forest)
