handpose_add_test(NAME model_tests
  SOURCES
    load_skinned_mesh_test.cc
  DEPS handpose::model
  LABELS model)
