handpose_add_test(NAME model_tests
  SOURCES
    fit_keypoints_test.cc
    load_skinned_mesh_test.cc
  DEPS handpose::model
  LABELS model)
