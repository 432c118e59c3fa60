handpose_add_test(NAME model_tests
  SOURCES
    check_gltf_structure_test.cc
    dataset_users_test.cc
    decimate_skinned_mesh_test.cc
    fit_keypoints_test.cc
    generate_default_hand_test.cc
    hand_keypoints_test.cc
    hand_rig_test.cc
    hand_shape_test.cc
    libhand_pose_test.cc
    mirror_hand_model_test.cc
    load_skinned_mesh_test.cc
    pose_coefficients_test.cc
    pose_file_test.cc
    reduced_pose_test.cc
    skinned_mesh_test.cc
    thicken_hand_mesh_test.cc
  DEPS handpose::model handpose::testing_model
  LABELS model)
