handpose_add_module(NAME forest
  SOURCES
    src/clean_hand_mask.cc
    src/decision_forest.cc
    src/depth_feature.cc
    src/segmentation_dataset.cc
    src/train_forest.cc
  PUBLIC_DEPS handpose::core
  PRIVATE_DEPS opencv_imgproc)
