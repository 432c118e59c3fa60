handpose_add_module(NAME forest
  SOURCES
    src/clean_hand_mask.cc
    src/decision_forest.cc
    src/depth_feature.cc
    src/learning_curve.cc
    src/median_filter_mask.cc
    src/flood_fill_depth.cc
    src/forest_shards.cc
    src/forest_training_set.cc
    src/hand_color_distance.cc
    src/keep_largest_blobs.cc
    src/label_dataset_from_color.cc
    src/label_hand_from_color.cc
    src/segmentation_dataset.cc
    src/threshold_bin_search.cc
    src/train_forest.cc
  PUBLIC_DEPS handpose::core
  PRIVATE_DEPS opencv_imgproc)
